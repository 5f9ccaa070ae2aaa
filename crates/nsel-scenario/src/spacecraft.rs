//! The spacecraft of a scenario: its names for messages, its mass and engine for propellant, its
//! solar-pressure area and coefficient (kept for the perturbed dynamics).

use nsel_ccsds::burn_delta_mass_kg;
use nsel_core::plan::Plan;

/// What a scenario knows of the spacecraft; each field is optional, and what needs one says so.
#[derive(Debug, Clone, Default, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Spacecraft {
    /// `OBJECT_NAME` of written messages (default: the scenario's name, else "nsel").
    pub object_name: Option<String>,
    /// `OBJECT_ID` of written messages, e.g. the international designator (default "UNKNOWN").
    pub object_id: Option<String>,
    /// Mass at the start of the plan, kg.
    pub mass_kg: Option<f64>,
    /// Specific impulse of the thrusters, s.
    pub isp_s: Option<f64>,
    /// Area facing the Sun for solar radiation pressure, m^2.
    pub srp_area_m2: Option<f64>,
    /// Solar radiation pressure coefficient Cr.
    pub cr: Option<f64>,
}

impl Spacecraft {
    /// Takes from an OPM what the scenario did not give: its object name and id, and its spacecraft
    /// parameters (MASS, SOLAR_RAD_AREA, SOLAR_RAD_COEFF).
    pub fn fill_from_opm(&mut self, opm: &nsel_ccsds::Opm) {
        self.object_name
            .get_or_insert_with(|| opm.metadata.object_name.clone());
        self.object_id
            .get_or_insert_with(|| opm.metadata.object_id.clone());
        if let Some(p) = &opm.spacecraft {
            self.mass_kg = self.mass_kg.or(p.mass_kg);
            self.srp_area_m2 = self.srp_area_m2.or(p.srp_area_m2);
            self.cr = self.cr.or(p.srp_coeff);
        }
    }

    /// Each burn's propellant, kg (positive), by the rocket equation
    /// `m_after = m_before exp(-|dv| / (Isp g0))` with the mass decreasing burn by burn
    /// (g0 = 9.80665 m/s^2, the standard gravity of the 3rd CGPM); `None` without mass and Isp.
    pub fn propellant_kg(&self, plan: &Plan) -> Option<Vec<f64>> {
        let (mut mass, isp) = (self.mass_kg?, self.isp_s?);
        let mut out = Vec::with_capacity(plan.burns.len());
        for burn in &plan.burns {
            let used = -burn_delta_mass_kg(mass, isp, burn.magnitude())?;
            mass -= used;
            out.push(used);
        }
        Some(out)
    }
}
