//! A short station-keeping campaign at 19.2 E under the full model: the box holds, and the
//! cycles' dv matches the free drift they fight (Soop 1994: N-S dv = v |di|, E-W dv =
//! a |lambda_ddot| T / 3 plus the eccentricity control).

use core::ops::ControlFlow;

use nsel_sim::earth::EarthOrientation;
use nsel_sim::propagator::{ForceSelection, Perturbed};
use nsel_sim::stationkeeping::mean::{Point, mean_elements};
use nsel_sim::stationkeeping::{StationSettings, station_keep};

#[path = "../examples/common/station_case.rs"]
mod station_case;
use station_case::{A_GEO, T0, selection};

#[test]
fn three_cycles_at_19_2_east_hold_the_box_at_the_free_drift_cost() {
    let eo = EarthOrientation::default();
    let settings = StationSettings {
        duration_s: 42.0 * 86_400.0,
        ..station_case::settings(19.2)
    };
    let initial = eo.earth_fixed_equatorial_state(T0, settings.longitude, A_GEO);
    let mut seen = 0;
    let campaign = station_keep(&initial, T0, &selection(), eo, &settings, &mut |c| {
        seen += 1;
        assert_eq!(c.count, 3);
        ControlFlow::Continue(())
    })
    .unwrap();
    assert_eq!(seen, 3);
    for c in &campaign.cycles {
        eprintln!(
            "cycle {}: dv {:.4} NS {:.4} EW {:.4} ecc {:.4} lon {:.4} lat {:.4} acc {:.3e} deg/d2",
            c.index,
            c.dv,
            c.dv_north_south,
            c.dv_east_west,
            c.dv_eccentricity,
            c.max_abs_longitude_offset.to_degrees(),
            c.max_abs_latitude.to_degrees(),
            c.longitude_acceleration.to_degrees() * 86_400.0f64.powi(2)
        );
    }
    assert_eq!(campaign.time_outside_box_s(), 0.0);
    assert!(campaign.max_abs_longitude_offset() < settings.longitude_box);
    assert!(campaign.max_abs_latitude() < settings.latitude_box);
    // The box is judged at most every 10 minutes.
    assert!(
        campaign
            .points
            .windows(2)
            .all(|w| w[1].t_tt_j2000_s - w[0].t_tt_j2000_s <= 600.0 + 1e-6)
    );

    // The free drift of the same start over the cycles after the first (the first one only moves
    // the vectors from the slot's geostationary state onto their circles).
    let p = Perturbed::from_selection(&selection(), eo).unwrap();
    let points: Vec<Point> = p
        .sample(&initial, T0, 44.0 * 86_400.0, 600.0)
        .unwrap()
        .iter()
        .map(|s| Point::new(s, settings.longitude, nsel_sim::constants::MU_EARTH, &eo).unwrap())
        .collect();
    let (c1, c2) = (&campaign.cycles[1], &campaign.cycles[2]);
    let m1 = mean_elements(&points, c1.t_start).unwrap();
    let m2 = mean_elements(&points, c2.t_end).unwrap();
    let di = (m2.i_vector[0] - m1.i_vector[0]).hypot(m2.i_vector[1] - m1.i_vector[1]);
    let v = (nsel_sim::constants::MU_EARTH / A_GEO).sqrt();
    let ns = c1.dv_north_south + c2.dv_north_south;
    eprintln!("N-S {ns} m/s vs v di {} m/s", v * di);
    assert!((ns / (v * di) - 1.0).abs() < 0.1);
    // E-W: a |lambda_ddot| T / 3 over the two cycles, plus the eccentricity control.
    let acc = c1.longitude_acceleration.abs();
    let span = c2.t_end - c1.t_start;
    let drift = A_GEO * acc * span / 3.0;
    let ew = c1.dv_east_west + c2.dv_east_west;
    let ecc = c1.dv_eccentricity + c2.dv_eccentricity;
    eprintln!("E-W {ew} m/s vs {drift} + {ecc} m/s");
    assert!((ew / (drift + ecc) - 1.0).abs() < 0.3);
    // Propellant by the rocket equation at 290 s.
    let kg: f64 = campaign
        .maneuvers
        .iter()
        .filter_map(|m| m.propellant_kg)
        .sum();
    assert!((kg / (3000.0 * campaign.dv_total() / (290.0 * 9.806_65)) - 1.0).abs() < 0.01);
}

/// The acceptance year at one slot (run with `--release ... --ignored --nocapture`; about 2 s each
/// in release, 5 s in the test profile; `examples/station_year.rs` times it): the campaign, the free drift of the same start over the year (full model)
/// and the geopotential-only longitude acceleration at the slot.
fn year_at(longitude_deg: f64) {
    let eo = EarthOrientation::default();
    let settings = station_case::settings(longitude_deg);
    let initial = eo.earth_fixed_equatorial_state(T0, settings.longitude, A_GEO);
    let clock = std::time::Instant::now();
    let campaign = station_keep(&initial, T0, &selection(), eo, &settings, &mut |_| {
        ControlFlow::Continue(())
    })
    .unwrap();
    let t_campaign = clock.elapsed().as_secs_f64();
    let clock = std::time::Instant::now();
    let p = Perturbed::from_selection(&selection(), eo).unwrap();
    let free = p.sample(&initial, T0, 366.0 * 86_400.0, 600.0).unwrap();
    let t_free = clock.elapsed().as_secs_f64();
    let mu = nsel_sim::constants::MU_EARTH;
    let points: Vec<Point> = free
        .iter()
        .map(|s| Point::new(s, settings.longitude, mu, &eo).unwrap())
        .collect();
    let (m0, m1) = (
        mean_elements(&points, T0 + 0.5 * 86_400.0).unwrap(),
        mean_elements(&points, T0 + 365.0 * 86_400.0).unwrap(),
    );
    let di = (m1.i_vector[0] - m0.i_vector[0]).hypot(m1.i_vector[1] - m0.i_vector[1]);
    let v = (mu / A_GEO).sqrt();
    let geo = ForceSelection {
        gravity: Some((8, 8)),
        sun: false,
        moon: false,
        srp: None,
    };
    let pg = Perturbed::from_selection(&geo, eo).unwrap();
    let gpoints: Vec<Point> = pg
        .sample(&initial, T0, 30.0 * 86_400.0, 600.0)
        .unwrap()
        .iter()
        .map(|s| Point::new(s, settings.longitude, mu, &eo).unwrap())
        .collect();
    let acc = nsel_sim::stationkeeping::mean::LongitudeFit::new(&gpoints)
        .unwrap()
        .acceleration;
    let year = 365.0 * 86_400.0;
    let ew_ref = A_GEO * acc.abs() * year / 3.0;
    println!(
        "YEAR {longitude_deg} E: dv {:.3} NS {:.3} (v di {:.3}, {:+.1}%) EW {:.3} (a|acc|T/3 {:.3} + ecc {:.3}, {:+.1}%) \
         per-year {:.3} lon {:.4} lat {:.4} outside {} s; acc_geo {:.3e} deg/d2; di {:.4} deg; maneuvers {}; \
         campaign {:.1} s, free drift {:.1} s",
        campaign.dv_total(),
        campaign.dv_north_south(),
        v * di,
        100.0 * (campaign.dv_north_south() / (v * di) - 1.0),
        campaign.dv_east_west(),
        ew_ref,
        campaign.dv_eccentricity(),
        100.0 * (campaign.dv_east_west() / (ew_ref + campaign.dv_eccentricity()) - 1.0),
        campaign.dv_per_year(),
        campaign.max_abs_longitude_offset().to_degrees(),
        campaign.max_abs_latitude().to_degrees(),
        campaign.time_outside_box_s(),
        acc.to_degrees() * 86_400.0f64.powi(2),
        di.to_degrees(),
        campaign.maneuvers.len(),
        t_campaign,
        t_free,
    );
}

#[test]
#[ignore = "a year of station keeping: seconds in release"]
fn year_at_19_2_east() {
    year_at(19.2);
}

#[test]
#[ignore = "a year of station keeping: seconds in release"]
fn year_at_75_east() {
    year_at(75.0);
}

#[test]
#[ignore = "a year of station keeping: seconds in release"]
fn year_at_30_east() {
    year_at(30.0);
}
