//! Element conversions: round trips, an independent textbook cross-check, conventions, domain errors.
mod common;

use approx::assert_relative_eq;
use common::*;
use nsel::{CartesianState, ClassicalElements, Error, NonsingularElements};

#[test]
fn classical_to_cartesian_matches_textbook() {
    for (name, c) in test_orbits() {
        let s = CartesianState::from_classical(&c, MU).unwrap();
        let (r, v) = textbook_cartesian(&c, MU);
        assert!(
            (s.r - r).norm() <= 1e-14 * r.norm() * 10.0,
            "{name}: r {:e}",
            (s.r - r).norm()
        );
        assert!(
            (s.v - v).norm() <= 1e-13 * v.norm(),
            "{name}: v {:e}",
            (s.v - v).norm()
        );
    }
}

#[test]
fn round_trips_at_singular_geometry() {
    for (name, c) in test_orbits() {
        let s = CartesianState::from_classical(&c, MU).unwrap();
        let n = s.to_nonsingular(MU).unwrap();
        let s2 = CartesianState::from_nonsingular(&n, MU).unwrap();
        assert!((s.r - s2.r).norm() <= 1e-12 * s.r.norm(), "{name}");
        assert!((s.v - s2.v).norm() <= 1e-12 * s.v.norm(), "{name}");
        let c2 = s.to_classical(MU).unwrap();
        let s3 = CartesianState::from_classical(&c2, MU).unwrap();
        assert!((s.r - s3.r).norm() <= 1e-12 * s.r.norm(), "{name}");
    }
}

#[test]
fn conventions_at_zero_eccentricity_and_inclination() {
    let c = ClassicalElements::new(A_GEO, 0.0, 0.0, 0.3, 0.4, 0.5).unwrap();
    let n = c.to_nonsingular().unwrap();
    assert_eq!((n.xi, n.eta, n.zeta, n.psi), (0.0, 0.0, 0.0, 0.0));
    assert_relative_eq!(n.lambda, 1.2, epsilon = 1e-15);
    let back = ClassicalElements::from_nonsingular(&n).unwrap();
    // e = 0: argp = 0; i = 0: raan = 0; all of the longitude is in f.
    assert_eq!((back.raan, back.argp), (0.0, 0.0));
    assert_relative_eq!(back.f, 1.2, epsilon = 1e-15);
    // From a Cartesian state too: no NaN anywhere.
    let s = CartesianState::from_classical(&c, MU).unwrap();
    let cc = s.to_classical(MU).unwrap();
    for x in [cc.a, cc.e, cc.i, cc.raan, cc.argp, cc.f] {
        assert!(x.is_finite());
    }
    let lon = (cc.raan + cc.argp + cc.f).rem_euclid(std::f64::consts::TAU);
    assert_relative_eq!(lon, 1.2, epsilon = 1e-12);
}

#[test]
fn nonsingular_definition_eq1() {
    let c = ClassicalElements::new(A_GEO, 0.2, 10.0 * DEG, 35.0 * DEG, 60.0 * DEG, 200.0 * DEG)
        .unwrap();
    let n = NonsingularElements::from_classical(&c).unwrap();
    assert_relative_eq!(n.xi, 0.2 * (95.0 * DEG).sin(), epsilon = 1e-16);
    assert_relative_eq!(n.eta, 0.2 * (95.0 * DEG).cos(), epsilon = 1e-16);
    assert_relative_eq!(
        n.zeta,
        (5.0 * DEG).sin() * (35.0 * DEG).sin(),
        epsilon = 1e-16
    );
    assert_relative_eq!(
        n.psi,
        (5.0 * DEG).sin() * (35.0 * DEG).cos(),
        epsilon = 1e-16
    );
    assert_relative_eq!(n.lambda, 295.0 * DEG, epsilon = 1e-14);
    // Eq (7): the radius.
    assert_relative_eq!(
        n.radius(),
        c.a * (1.0 - 0.04) / (1.0 + 0.2 * c.f.cos()),
        max_relative = 1e-15
    );
}

/// How much precision the set loses towards i = 180 deg (documented in `elements`).
#[test]
fn retrograde_precision_loss() {
    let mut worst = Vec::new();
    for i_deg in [90.0, 150.0, 170.0, 179.0, 179.9, 179.99, 179.999] {
        let mut w: f64 = 0.0;
        for k in 0..36 {
            let c =
                ClassicalElements::new(A_GEO, 0.1, i_deg * DEG, k as f64 * 10.0 * DEG, 0.7, 2.0)
                    .unwrap();
            let s = CartesianState::from_classical(&c, MU).unwrap();
            let s2 = CartesianState::from_nonsingular(&s.to_nonsingular(MU).unwrap(), MU).unwrap();
            w = w.max((s.r - s2.r).norm() / s.r.norm());
        }
        worst.push((i_deg, w));
    }
    for (i_deg, w) in &worst {
        let cos_half = (0.5 * i_deg * DEG).cos();
        // An error bound proportional to eps / cos^2(i/2), with margin.
        let bound = 1e-15 + 64.0 * f64::EPSILON / (cos_half * cos_half);
        assert!(*w <= bound, "i = {i_deg}: {w:e} > {bound:e}");
        if *i_deg <= 170.0 {
            assert!(*w <= 1e-12, "i = {i_deg}: {w:e}");
        }
    }
}

#[test]
fn domain_errors_name_the_field() {
    let bad = [
        (
            ClassicalElements {
                a: -1.0,
                e: 0.0,
                i: 0.0,
                raan: 0.0,
                argp: 0.0,
                f: 0.0,
            },
            "a",
        ),
        (
            ClassicalElements {
                a: 1e7,
                e: 1.0,
                i: 0.0,
                raan: 0.0,
                argp: 0.0,
                f: 0.0,
            },
            "e",
        ),
        (
            ClassicalElements {
                a: 1e7,
                e: -0.1,
                i: 0.0,
                raan: 0.0,
                argp: 0.0,
                f: 0.0,
            },
            "e",
        ),
        (
            ClassicalElements {
                a: 1e7,
                e: 0.1,
                i: std::f64::consts::PI,
                raan: 0.0,
                argp: 0.0,
                f: 0.0,
            },
            "i",
        ),
        (
            ClassicalElements {
                a: 1e7,
                e: 0.1,
                i: -0.1,
                raan: 0.0,
                argp: 0.0,
                f: 0.0,
            },
            "i",
        ),
    ];
    for (c, field) in bad {
        match c.to_nonsingular() {
            Err(Error::OutOfDomain { field: f, .. }) => assert_eq!(f, field),
            other => panic!("{field}: {other:?}"),
        }
    }
    let nan = ClassicalElements {
        a: 1e7,
        e: 0.1,
        i: 0.1,
        raan: f64::NAN,
        argp: 0.0,
        f: 0.0,
    };
    assert!(matches!(
        nan.validate(),
        Err(Error::NonFinite { field: "raan", .. })
    ));
    // Hyperbolic, rectilinear, at the origin, retrograde equatorial.
    let hyper = CartesianState::new([7e6, 0.0, 0.0], [0.0, 20e3, 0.0]).unwrap();
    assert!(matches!(
        hyper.to_nonsingular(MU),
        Err(Error::OutOfDomain { .. })
    ));
    let line = CartesianState::new([7e6, 0.0, 0.0], [1e3, 0.0, 0.0]).unwrap();
    assert!(matches!(
        line.to_nonsingular(MU),
        Err(Error::DegenerateState { .. })
    ));
    assert!(CartesianState::new([0.0; 3], [1.0, 0.0, 0.0]).is_err());
    let retro = CartesianState::new([7e6, 0.0, 0.0], [0.0, -7.5e3, 0.0]).unwrap();
    assert!(matches!(
        retro.to_nonsingular(MU),
        Err(Error::OutOfDomain { field: "i", .. })
    ));
    assert!(matches!(
        CartesianState::from_nonsingular(
            &NonsingularElements::new(1e7, 0.0, 0.0, 0.6, 0.0, 0.0).unwrap(),
            -1.0
        ),
        Err(Error::OutOfDomain { field: "mu", .. })
    ));
}
