//! Operational limits (issue #15): the per-burn cap, allowed axes, per-axis caps and burn windows,
//! on both back ends, with their certificates; infeasibility under the limits with a dual ray and
//! the smallest feasible cap; the limits in the feedback and shooting loops; time windows at the
//! flown burn times, over correction orbits and a phase horizon.
mod common;

use common::*;
use nalgebra::{DMatrix, Vector5};
use nsel::kepler::mean_longitude;
use nsel::plan::examples::paper_example;
use nsel::plan::limits::{Axes, LimitedProblem, Limits, TimeWindows, Windows, min_feasible_cap};
use nsel::plan::{
    BurnLocations, ImpulseProblem, ImpulseSolution, Plan, PlanConfig, SolverKind, SolverOptions,
    Strategy, TargetElements, burn_longitudes, burn_times, control_matrix, plan, solve,
};
use nsel::{CartesianState, ClassicalElements};
use nsel::{Error, LimitEvidence};

/// Example `k`'s first orbit: B, de and the burn longitudes.
fn first_orbit(k: u32) -> (DMatrix<f64>, Vector5<f64>, Vec<f64>) {
    let s = paper_example(k).unwrap();
    let n0 = s.initial.to_nonsingular().unwrap();
    let b = control_matrix(&n0, s.burn_spacing, MU).unwrap();
    let de = s.target_elements().unwrap().error_from(&n0);
    let longitudes = burn_longitudes(n0.lambda, s.burn_spacing).unwrap();
    (b, de, longitudes)
}

fn limited(limits: &Limits, k: u32) -> (LimitedProblem, DMatrix<f64>, Vector5<f64>, Vec<bool>) {
    let (b, de, longitudes) = first_orbit(k);
    let open = limits.open_slots(&longitudes, &vec![0.0; longitudes.len()]);
    let p = LimitedProblem::new(&b, &de, &Vector5::zeros(), limits, Some(&open)).unwrap();
    (p, b, de, open.mask())
}

fn solve_with(p: &LimitedProblem, kind: SolverKind) -> nsel::Result<ImpulseSolution> {
    p.solve(&SolverOptions::new(kind), None)
}

fn cap(u: f64) -> Limits {
    Limits {
        max_dv_per_burn: Some(u),
        ..Limits::NONE
    }
}

fn axes_tn() -> Limits {
    Limits {
        axes: Axes::parse("tn").unwrap(),
        ..Limits::NONE
    }
}

fn window_0_180() -> Limits {
    Limits {
        windows: Windows::from_deg(&[[0.0, 180.0]]).unwrap(),
        ..Limits::NONE
    }
}

/// `||B dv - de||` relative, in the row-equilibrated sense of the solution's own residual.
fn misses(b: &DMatrix<f64>, de: &Vector5<f64>, s: &ImpulseSolution) -> f64 {
    let dv: Vec<f64> = s.dv.iter().flatten().copied().collect();
    let made = b * nalgebra::DVector::from_vec(dv);
    (0..5)
        .map(|i| {
            let scale = b.row(i).amax();
            ((made[i] - de[i]) / scale).abs() / (de[i] / scale).abs().max(1e-300)
        })
        .fold(0.0, f64::max)
}

#[test]
fn example3_first_orbit_under_each_limit_agrees_and_is_certified() {
    for (name, limits) in [
        ("cap 0.5", cap(0.5)),
        ("axes tn", axes_tn()),
        ("window 0-180", window_0_180()),
    ] {
        let (p, b, de, open) = limited(&limits, 3);
        let s = solve_with(&p, SolverKind::Structured).unwrap();
        let c = solve_with(&p, SolverKind::Clarabel).unwrap();
        let unlimited = solve(
            &ImpulseProblem::new(&b, &de).unwrap(),
            &SolverOptions::default(),
            None,
        )
        .unwrap();
        println!(
            "{name}: structured {:.12} (gap {:.2e}) clarabel {:.12} (gap {:.2e}) unlimited {:.6} viol {:.2e} {:.2e} resid {:.2e}",
            s.cost,
            s.relative_gap(),
            c.cost,
            c.relative_gap(),
            unlimited.cost,
            limits.violation(&s.dv, &open),
            limits.violation(&c.dv, &open),
            s.constraint_residual
        );
        assert!(
            (s.cost - c.cost).abs() <= 1e-8 * c.cost,
            "{name}: back ends disagree"
        );
        assert!(
            s.relative_gap() <= 1e-9 && s.relative_gap() >= -1e-12,
            "{name}: gap"
        );
        assert!(c.relative_gap() <= 1e-9, "{name}: clarabel gap");
        assert!(
            limits.violation(&s.dv, &open) <= 1e-9,
            "{name}: structured violates"
        );
        assert!(
            limits.violation(&c.dv, &open) <= 1e-9,
            "{name}: clarabel violates"
        );
        assert!(s.constraint_residual <= 1e-9);
        assert!(misses(&b, &de, &s) <= 1e-9, "{name}: misses the target");
        // A limit binds: the cost rises above the unlimited optimum.
        assert!(
            s.cost > unlimited.cost * (1.0 + 1e-6),
            "{name}: does not bind"
        );
    }
}

#[test]
fn all_three_limits_together_are_infeasible_with_a_dual_ray() {
    let limits = Limits {
        max_dv_per_burn: Some(0.5),
        ..Limits {
            windows: window_0_180().windows,
            ..axes_tn()
        }
    };
    let (p, b, de, open) = limited(&limits, 3);
    for kind in [SolverKind::Structured, SolverKind::Clarabel] {
        let e = solve_with(&p, kind).unwrap_err();
        let Error::Limited {
            limit,
            cap_m_s,
            min_feasible_cap_m_s: Some(min),
            evidence: LimitEvidence::DualRay { ray, bound_m_s },
            ..
        } = &e
        else {
            panic!("{kind}: {e}");
        };
        assert_eq!(*limit, "max_dv_per_burn_m_s");
        assert_eq!(*cap_m_s, Some(0.5));
        assert!(e.to_string().contains("max_dv_per_burn_m_s"), "{e}");
        // The ray certifies it, recomputed here from B: sum_j ||B_j^T ray|| <= 1 over the open
        // burns and allowed axes, and ray . de above the cap.
        let (ray, de_ray) = (nalgebra::DVector::from_column_slice(ray), ray_dot(ray, &de));
        let mut h = 0.0;
        for j in (0..b.ncols() / 3).filter(|&j| open[j]) {
            let g: Vec<f64> = (1..3).map(|k| b.column(3 * j + k).dot(&ray)).collect();
            h += (g[0] * g[0] + g[1] * g[1]).sqrt();
        }
        assert!(h <= 1.0 + 1e-9, "ray not dual feasible: {h}");
        assert!((de_ray - bound_m_s).abs() <= 1e-9 * bound_m_s && *bound_m_s > 0.5);
        assert!(*min >= *bound_m_s && *min <= bound_m_s * (1.0 + 1e-7));
        // With a cap 1% above the smallest feasible one it solves, every burn within it.
        let wider = Limits {
            max_dv_per_burn: Some(min * 1.01),
            ..limits
        };
        let (q, _, _, _) = limited(&wider, 3);
        let s = solve_with(&q, kind).unwrap();
        assert!(wider.violation(&s.dv, &open) <= 1e-9 && s.relative_gap() <= 1e-8);
    }
}

fn ray_dot(ray: &[f64], de: &Vector5<f64>) -> f64 {
    ray.iter().zip(de.iter()).map(|(a, b)| a * b).sum()
}

#[test]
fn min_feasible_cap_matches_a_bisection_on_clarabel() {
    let (b, de, _) = first_orbit(2);
    let min = min_feasible_cap(&b, de.as_slice(), Axes::RTN).unwrap();
    assert!(min.lower <= min.upper && min.upper <= min.lower * (1.0 + 1e-7));
    let feasible = |u: f64| {
        let p = LimitedProblem::new(&b, &de, &Vector5::zeros(), &cap(u), None).unwrap();
        p.solve(&SolverOptions::new(SolverKind::Clarabel), None)
            .is_ok()
    };
    assert!(feasible(min.upper * (1.0 + 1e-6)));
    assert!(!feasible(min.lower * (1.0 - 1e-6)));
    // The plan it reports has its largest burn at the cap.
    let largest = min
        .dv
        .iter()
        .map(|d| (d[0] * d[0] + d[1] * d[1] + d[2] * d[2]).sqrt())
        .fold(0.0, f64::max);
    assert!((largest - min.upper).abs() <= 1e-12 * min.upper);
}

#[test]
fn example2_under_a_half_metre_per_second_cap_is_infeasible_and_converges_above_the_minimum() {
    let s = paper_example(2).unwrap();
    let initial = nsel::CartesianState::from_classical(&s.initial, MU).unwrap();
    let target = s.target_elements().unwrap();
    let base = PlanConfig::new(s.burn_spacing, s.revolutions);
    let tight = PlanConfig {
        limits: cap(0.5),
        ..base
    };
    // One orbit needs 1.66 m/s; the three revolutions planned as one problem need about a third.
    let (b, de, _) = first_orbit(2);
    let one_orbit = min_feasible_cap(&b, de.as_slice(), Axes::RTN)
        .unwrap()
        .value();
    let e = plan(&initial, &target, &tight).unwrap_err();
    let Error::Limited {
        limit: "max_dv_per_burn_m_s",
        min_feasible_cap_m_s: Some(min),
        revolutions: Some(3),
        ..
    } = e
    else {
        panic!("{e}");
    };
    assert!(
        (min * 3.0 - one_orbit).abs() <= 0.01 * one_orbit,
        "{min} vs {one_orbit}"
    );
    let message = e.to_string();
    assert!(
        message.contains("smallest feasible cap")
            && message.contains("3 revolutions planned as one problem"),
        "{message}"
    );
    println!("{message}");
    // Above the horizon's smallest cap the change is spread over the three revolutions. Shooting
    // lands on the target; feedback keeps the last revolution's linear-model residual (its share
    // of the change is a third, so is its residual: hundreds of metres in a).
    for strategy in [Strategy::Feedback, Strategy::Shooting] {
        let config = PlanConfig {
            limits: cap(min * 1.01),
            ..base.with_strategy(strategy)
        };
        let p = plan(&initial, &target, &config).unwrap();
        for r in &p.revolutions {
            assert!(config.limits.violation(&r.solution.dv, &[true; 12]) <= 1e-9);
            assert!(r.solution.relative_gap() <= 1e-8);
        }
        match strategy {
            Strategy::Shooting => assert!(p.converged()),
            _ => assert!(p.final_error_nonsingular()[0].abs() < 1e3),
        }
        println!("{strategy:?}, spread: {} m/s", p.total_dv());
    }
    // Above the one-orbit cap, the revolutions are planned one at a time, and both converge.
    for strategy in [Strategy::Feedback, Strategy::Shooting] {
        let config = PlanConfig {
            limits: cap(one_orbit * 1.01),
            ..base.with_strategy(strategy)
        };
        let p = plan(&initial, &target, &config).unwrap();
        assert!(p.converged(), "{strategy:?}");
        for r in &p.revolutions {
            assert!(config.limits.violation(&r.solution.dv, &[true; 12]) <= 1e-9);
        }
        println!("{strategy:?}, one orbit at a time: {} m/s", p.total_dv());
    }
}

#[test]
fn no_limits_give_the_unlimited_solution_bit_for_bit() {
    for k in 1..=3 {
        let (b, de, longitudes) = first_orbit(k);
        let open = Limits::NONE.open_slots(&longitudes, &vec![0.0; longitudes.len()]);
        let limited =
            LimitedProblem::new(&b, &de, &Vector5::zeros(), &Limits::NONE, Some(&open)).unwrap();
        let plain = ImpulseProblem::new(&b, &de).unwrap();
        for kind in [SolverKind::Structured, SolverKind::Clarabel] {
            let options = SolverOptions::new(kind);
            assert_eq!(
                limited.solve(&options, None).unwrap(),
                solve(&plain, &options, None).unwrap()
            );
        }
    }
}

#[test]
fn one_axis_per_axis_caps_and_empty_windows() {
    // Only the cross-track axis: the in-plane elements cannot move, named as the axes' doing.
    let n_only = Limits {
        axes: Axes::parse("n").unwrap(),
        ..Limits::NONE
    };
    let (b, de, _) = first_orbit(3);
    let e = LimitedProblem::new(&b, &de, &Vector5::zeros(), &n_only, None).unwrap_err();
    assert!(matches!(e, Error::Limited { limit: "axes", .. }), "{e}");
    // Example 1 (an inclination change) needs only n: one axis, a cone |dv| <= t, both back ends.
    let (b1, de1, _) = first_orbit(1);
    let p = LimitedProblem::new(&b1, &de1, &Vector5::zeros(), &n_only, None).unwrap();
    let s = solve_with(&p, SolverKind::Structured).unwrap();
    let c = solve_with(&p, SolverKind::Clarabel).unwrap();
    assert!(
        (s.cost - c.cost).abs() <= 1e-8 * c.cost && s.dv.iter().all(|d| d[0] == 0.0 && d[1] == 0.0)
    );
    // Per-axis caps go to Clarabel whichever solver is asked for, and hold.
    let boxed = Limits {
        axis_max: [None, Some(0.3), Some(2.0)],
        ..Limits::NONE
    };
    let p = LimitedProblem::new(&b, &de, &Vector5::zeros(), &boxed, None).unwrap();
    let s = solve_with(&p, SolverKind::Structured).unwrap();
    println!(
        "boxed: cost {} gap {:e} violation {:e}",
        s.cost,
        s.relative_gap(),
        boxed.violation(&s.dv, &[true; 72])
    );
    assert!(boxed.violation(&s.dv, &[true; 72]) <= 1e-9 && s.relative_gap() <= 1e-8);
    // Bad windows and caps name their key.
    for w in [
        vec![[10.0, 10.0]],
        vec![[0.0, 200.0], [100.0, 300.0]],
        vec![[-1.0, 10.0]],
        vec![[0.0, 361.0]],
    ] {
        let e = Windows::from_deg(&w).unwrap_err();
        assert!(e.to_string().contains("windows_deg"), "{e}");
    }
    assert!(
        cap(-1.0)
            .validate()
            .unwrap_err()
            .to_string()
            .contains("max_dv_per_burn_m_s")
    );
    assert!(Axes::parse("tx").is_err() && Axes::parse("").is_err() && Axes::parse("tt").is_err());
}

/// When the limits make one orbit infeasible, the remaining revolutions are planned as one
/// problem, which spreads the change over them: Example 3 under all three limits (infeasible in
/// one orbit, smallest cap 0.91 m/s) is planned over its three revolutions, on both back ends,
/// every burn within the limits, and shooting lands on the target. With one revolution it stays
/// infeasible, and the message says to spread the change.
#[test]
fn a_horizon_spreads_what_one_orbit_cannot_make() {
    let s = paper_example(3).unwrap();
    let initial = nsel::CartesianState::from_classical(&s.initial, MU).unwrap();
    let target = s.target_elements().unwrap();
    let limits = Limits {
        max_dv_per_burn: Some(0.5),
        ..Limits {
            windows: window_0_180().windows,
            ..axes_tn()
        }
    };
    let base = PlanConfig {
        limits,
        ..PlanConfig::new(s.burn_spacing, s.revolutions)
    };
    let mut totals = Vec::new();
    for strategy in [Strategy::Feedback, Strategy::Shooting] {
        for kind in [SolverKind::Structured, SolverKind::Clarabel] {
            let config = base.with_strategy(strategy).with_solver(kind);
            let p = plan(&initial, &target, &config).unwrap();
            assert_eq!(p.revolutions.len(), 3);
            for r in &p.revolutions {
                let (lon, t): (Vec<f64>, Vec<f64>) = p
                    .burns
                    .iter()
                    .filter(|b| b.revolution == r.revolution)
                    .map(|b| (b.longitude, b.t))
                    .unzip();
                let open = limits.open_slots(&lon, &t).mask();
                assert!(
                    limits.violation(&r.solution.dv, &open) <= 1e-9,
                    "{strategy:?}"
                );
                assert!(r.solution.relative_gap() <= 1e-8, "{strategy:?} {kind}");
            }
            if strategy == Strategy::Shooting {
                assert!(p.converged(), "{kind}");
            }
            totals.push(p.total_dv());
        }
    }
    // Both back ends agree, per strategy; spreading costs more than the unlimited 16.83 m/s.
    for pair in totals.chunks(2) {
        assert!((pair[0] - pair[1]).abs() <= 1e-8 * pair[0], "{totals:?}");
        assert!(pair[0] > 18.0 && pair[0] < 20.0, "{totals:?}");
    }
    let one = PlanConfig {
        revolutions: 1,
        ..base
    };
    let e = plan(&initial, &target, &one).unwrap_err();
    assert!(
        matches!(
            e,
            Error::Limited {
                revolutions: Some(1),
                ..
            }
        ),
        "{e}"
    );
    assert!(e.to_string().contains("spread the change"), "{e}");
}

fn time_windows(spans_s: &[[f64; 2]]) -> Limits {
    Limits {
        time_windows: TimeWindows::from_seconds(spans_s).unwrap(),
        ..Limits::NONE
    }
}

/// Every burn with any dv is flown inside a time window (to 1 microsecond).
fn assert_burns_within(p: &Plan, spans_s: &[[f64; 2]]) {
    for b in p.burns.iter().filter(|b| b.magnitude() > 0.0) {
        assert!(
            spans_s
                .iter()
                .any(|&[a, e]| b.t >= a - 1e-6 && b.t <= e + 1e-6),
            "burn {}.{} of {} m/s at t = {} s",
            b.revolution,
            b.index,
            b.magnitude(),
            b.t
        );
    }
}

/// Example 3 (e 0.2 -> 0.21) with a window over the second revolution but its last 3,100 s: the
/// burns planned by the frozen times near the end of it are flown later than planned (the change
/// of e moves the perigee passage by minutes), so only retiming at the flown times keeps them in.
/// Both strategies coast the first and the last revolutions.
#[test]
fn time_windows_hold_at_the_flown_burn_times_in_feedback_and_shooting() {
    let s = paper_example(3).unwrap();
    let initial = CartesianState::from_classical(&s.initial, MU).unwrap();
    let target = s.target_elements().unwrap();
    let window = [[86_400.0, 169_200.0]];
    for strategy in [Strategy::Feedback, Strategy::Shooting] {
        let base = PlanConfig::new(s.burn_spacing, 3).with_strategy(strategy);
        let config = PlanConfig {
            limits: time_windows(&window),
            ..base
        };
        let p = plan(&initial, &target, &config).unwrap();
        assert_burns_within(&p, &window);
        let costs: Vec<f64> = p.revolutions.iter().map(|r| r.cost()).collect();
        assert!(
            costs[0] == 0.0 && costs[1] > 16.0 && costs[2] == 0.0,
            "{costs:?}"
        );
        assert_eq!(p.burns.len(), 3 * 72);
        if strategy == Strategy::Shooting {
            assert!(p.converged());
        }
        println!("{strategy:?}: {costs:?}");
    }
    // Over the first half of the second revolution only, shooting costs more than without limits.
    let shooting = PlanConfig::new(s.burn_spacing, 3).with_strategy(Strategy::Shooting);
    let free = plan(&initial, &target, &shooting).unwrap().total_dv();
    let half = [[86_400.0, 129_600.0]];
    let config = PlanConfig {
        limits: time_windows(&half),
        ..shooting
    };
    let p = plan(&initial, &target, &config).unwrap();
    assert_burns_within(&p, &half);
    println!(
        "half a revolution: {} m/s, unlimited {free} m/s",
        p.total_dv()
    );
    assert!(p.converged() && p.total_dv() > 1.01 * free);
}

/// A window that opens no slot the plan reaches (before its start, or too short to make the
/// change) is `Error::Limited` naming `windows_utc`, whatever the strategy; free burn locations
/// with time windows are refused as with any limit.
#[test]
fn time_windows_that_open_nothing_reachable_are_limited() {
    let s = paper_example(3).unwrap();
    let initial = CartesianState::from_classical(&s.initial, MU).unwrap();
    let target = s.target_elements().unwrap();
    for window in [[-86_400.0, -1.0], [132_600.0, 133_800.0], [1e6, 2e6]] {
        for strategy in [Strategy::Feedback, Strategy::Shooting] {
            let config = PlanConfig {
                limits: time_windows(&[window]),
                ..PlanConfig::new(s.burn_spacing, 3).with_strategy(strategy)
            };
            let e = plan(&initial, &target, &config).unwrap_err();
            assert!(
                matches!(
                    e,
                    Error::Limited {
                        limit: "windows_utc",
                        revolutions: Some(3),
                        ..
                    }
                ),
                "{window:?} {strategy:?}: {e}"
            );
        }
    }
    let config = PlanConfig {
        limits: time_windows(&[[0.0, 1e6]]),
        ..PlanConfig::new(s.burn_spacing, 1).with_burn_locations(BurnLocations::Free)
    };
    let e = plan(&initial, &target, &config).unwrap_err();
    assert!(matches!(e, Error::Unsupported { .. }), "{e}");
}

/// With both kinds of window closing slots, the one to blame is named: the time windows when the
/// longitude windows alone would let the burns make the change, the longitude windows otherwise.
#[test]
fn the_binding_window_is_named() {
    let s = paper_example(3).unwrap();
    let n0 = s.initial.to_nonsingular().unwrap();
    let (b, de, longitudes) = first_orbit(3);
    let times = burn_times(&n0, &longitudes, MU).unwrap();
    let blamed = |windows_deg: &[[f64; 2]], windows_s: &[[f64; 2]]| {
        let limits = Limits {
            windows: Windows::from_deg(windows_deg).unwrap(),
            time_windows: TimeWindows::from_seconds(windows_s).unwrap(),
            ..Limits::NONE
        };
        let open = limits.open_slots(&longitudes, &times);
        let p = LimitedProblem::new(&b, &de, &Vector5::zeros(), &limits, Some(&open));
        match p.and_then(|p| p.solve(&SolverOptions::new(SolverKind::Structured), None)) {
            Err(Error::Limited { limit, .. }) => limit,
            other => panic!("{other:?}"),
        }
    };
    // Half an orbit of longitude is enough; its first slot alone (three of the five dof) is not.
    let first_slot = [[0.0, times[0] + 1.0]];
    assert_eq!(blamed(&[[0.0, 180.0]], &first_slot), "windows_utc");
    assert_eq!(blamed(&[[0.0, 180.0]], &[[-10.0, -1.0]]), "windows_utc");
    // One slot of longitude is not enough, whatever the time: with or without the time windows
    // closing it too.
    // (A window from 0 deg also opens the slot at 360 deg.)
    assert_eq!(blamed(&[[101.0, 107.0]], &[[0.0, 1e6]]), "windows_deg");
    assert_eq!(blamed(&[[101.0, 107.0]], &[[-10.0, -1.0]]), "windows_deg");
    assert_eq!(blamed(&[[0.0, 7.0]], &[[0.0, 20_000.0]]), "windows_utc");
    // The frozen times of the slots: the last is one period after the start.
    let period = nsel::kepler::period(&n0, MU).unwrap();
    assert!((times[71] - period).abs() <= 1e-6 * period && times[0] > 0.0);
}

/// A GEO relocation of 3 deg over four revolutions (a phase horizon), with burns allowed only in
/// the second and third: the burns stay in the window in the receding horizon (feedback, which
/// coasts the last revolution) and in shooting, and the shorter drift costs more.
#[test]
fn phase_horizon_under_time_windows() {
    let c = ClassicalElements::new(A_GEO, 0.0, 0.0, 0.0, 0.0, 0.0).unwrap();
    let initial = CartesianState::from_classical(&c, MU).unwrap();
    let l0 = mean_longitude(&c.to_nonsingular().unwrap()).unwrap();
    let target = TargetElements::from_classical(A_GEO, 0.0, 0.0, 0.0, 0.0)
        .unwrap()
        .with_mean_longitude(l0 + 3.0 * DEG)
        .unwrap();
    let period = 2.0 * std::f64::consts::PI * (A_GEO.powi(3) / MU).sqrt();
    let window = [[period + 1.0, 3.0 * period - 1.0]];
    for strategy in [Strategy::Feedback, Strategy::Shooting] {
        let base = PlanConfig::new(5.0 * DEG, 4).with_strategy(strategy);
        let free = plan(&initial, &target, &base).unwrap().total_dv();
        let config = PlanConfig {
            limits: time_windows(&window),
            ..base
        };
        let p = plan(&initial, &target, &config).unwrap();
        assert_burns_within(&p, &window);
        let phase = p.final_phase_error().unwrap().unwrap();
        println!(
            "{strategy:?}: {} m/s (unlimited {free} m/s), phase error {:e} deg",
            p.total_dv(),
            phase.to_degrees()
        );
        assert!(p.total_dv() > 1.5 * free && phase.abs() < 1e-3 * DEG);
        assert_eq!(p.revolutions[3].cost(), 0.0);
    }
}
