//! Physical constants, each with its source.

/// Earth's gravitational parameter, m^3/s^2: the one GM of nsel, shared with the planner
/// ([`nsel_core::MU_EARTH`], 398600.4418 km^3/s^2, the WGS-84 / IERS 2010 Table 1.1 value).
pub const MU_EARTH: f64 = nsel_core::MU_EARTH;

/// The Sun's gravitational parameter, m^3/s^2 (DE440, Park et al. 2021, AJ 161:105, Table 8:
/// GM_Sun = 132712440041.279419 km^3/s^2).
pub const MU_SUN: f64 = 1.327_124_400_412_794_2e20;

/// The Moon's gravitational parameter, m^3/s^2 (DE440, Park et al. 2021, Table 8:
/// GM_Moon = 4902.800118 km^3/s^2).
pub const MU_MOON: f64 = 4.902_800_118e12;

/// The astronomical unit, m (IAU 2012 Resolution B2, exact).
pub const AU: f64 = 149_597_870_700.0;

/// Solar radiation pressure at 1 AU, N/m^2 (Montenbruck & Gill 2000, Eq 3.69: P = 4.56e-6 N/m^2).
pub const SOLAR_PRESSURE_1AU: f64 = 4.56e-6;

/// Equatorial radius of the Sun, m (IAU 2015 Resolution B3 nominal solar radius, 695700 km).
pub const R_SUN: f64 = 6.957e8;

/// Equatorial radius of the Earth used for the shadow cone, m (IERS 2010 Table 1.1, 6378136.6 m).
pub const R_EARTH_SHADOW: f64 = 6_378_136.6;

/// Obliquity of the ecliptic at J2000, rad (IAU 2006, IERS 2010 Eq 5.40: 84381.406 arcsec).
/// It rotates the ecliptic Sun and Moon series of Montenbruck & Gill (Eq 3.45) into EME2000.
pub const OBLIQUITY_J2000: f64 = 84_381.406 * ARCSEC;

/// One arcsecond, rad.
pub const ARCSEC: f64 = core::f64::consts::PI / 648_000.0;
