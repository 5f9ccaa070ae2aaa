//! The propellant mass of an impulsive burn, for `MAN_DELTA_MASS` (CCSDS 502.0-B-3 Table 3-3).

/// Standard acceleration of gravity g0 (m/s^2), the conventional value of the 3rd CGPM (1901),
/// used to turn a specific impulse in seconds into an exhaust velocity.
pub const STANDARD_GRAVITY_M_S2: f64 = 9.806_65;

/// The mass change of an impulsive burn by the rocket equation (Tsiolkovsky):
/// `dm = m0 (exp(-dv / (g0 Isp)) - 1)`, negative as `MAN_DELTA_MASS` must be.
///
/// Units: `mass_before_kg` in kg, `isp_s` in s, `dv_m_s` in m/s; the result in kg.
///
/// # Returns
/// `None` unless the mass and Isp are positive and finite and dv is finite and not negative.
pub fn burn_delta_mass_kg(mass_before_kg: f64, isp_s: f64, dv_m_s: f64) -> Option<f64> {
    let valid = mass_before_kg.is_finite()
        && mass_before_kg > 0.0
        && isp_s.is_finite()
        && isp_s > 0.0
        && dv_m_s.is_finite()
        && dv_m_s >= 0.0;
    valid.then(|| mass_before_kg * (-dv_m_s / (STANDARD_GRAVITY_M_S2 * isp_s)).exp_m1())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rocket_equation() {
        // 2000 kg, Isp 300 s, 1 m/s: dm = -2000 (1 - exp(-1 / 2941.995)) = -0.679695... kg.
        let dm = burn_delta_mass_kg(2000.0, 300.0, 1.0).unwrap();
        assert!((dm + 0.679_695_286).abs() < 1e-9, "{dm}");
        // Mass ratio check: m1 / m0 = exp(-dv / (g0 Isp)).
        let dm = burn_delta_mass_kg(1000.0, 220.0, 50.0).unwrap();
        let ratio = (1000.0 + dm) / 1000.0;
        assert!((ratio.ln() + 50.0 / (STANDARD_GRAVITY_M_S2 * 220.0)).abs() < 1e-15);
        assert_eq!(burn_delta_mass_kg(1000.0, 220.0, 0.0), Some(0.0));
        assert_eq!(burn_delta_mass_kg(0.0, 220.0, 1.0), None);
        assert_eq!(burn_delta_mass_kg(1000.0, -1.0, 1.0), None);
        assert_eq!(burn_delta_mass_kg(1000.0, 220.0, f64::NAN), None);
    }
}
