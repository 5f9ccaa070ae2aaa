//! Control of the sixth element, the mean longitude (issue 13): its impulsive row and the horizon's
//! phase row against finite differences of exact impulses, GEO relocations against the two-burn
//! drift formula, a combined change, both back ends, and the five-element plans unchanged.
#![allow(clippy::needless_range_loop)]
mod common;

use common::*;
use nalgebra::Vector3;
use nsel::gve::mean_longitude_row;
use nsel::kepler::{mean_longitude, propagate, propagate_to_true_longitude};
use nsel::plan::control::phase::{PHASE_ROW, horizon_matrix};
use nsel::plan::examples::paper_example;
use nsel::plan::{Plan, PlanConfig, SolverKind, Strategy, TargetElements, control_matrix, plan};
use nsel::{CartesianState, ClassicalElements, FrameVector, HillFrame, NonsingularElements};

fn wrap_pi(x: f64) -> f64 {
    let w = x.rem_euclid(std::f64::consts::TAU);
    if w > std::f64::consts::PI {
        w - std::f64::consts::TAU
    } else {
        w
    }
}

/// The elements after an impulse `dv` (local frame, m/s) at `n`, exactly.
fn kicked(n: &NonsingularElements, dv: Vector3<f64>) -> NonsingularElements {
    let s = CartesianState::from_nonsingular(n, MU).unwrap();
    let frame = HillFrame::of(&s).unwrap();
    let after = s
        .with_impulse(frame.to_inertial(FrameVector::from_vector(dv)))
        .to_nonsingular(MU)
        .unwrap();
    // Continue the true longitude from the burn's.
    after.with_lambda(n.lambda + wrap_pi(after.lambda - n.lambda))
}

#[test]
fn mean_longitude_grows_at_the_mean_motion() {
    for (name, c) in test_orbits() {
        let n = c.to_nonsingular().unwrap();
        let dt = 5000.0;
        let later = propagate(&n, dt, MU).unwrap();
        let dl = wrap_pi(mean_longitude(&later).unwrap() - mean_longitude(&n).unwrap());
        let expected = wrap_pi(n.mean_motion(MU) * dt);
        assert!((dl - expected).abs() < 1e-12, "{name}: {dl} vs {expected}");
    }
}

#[test]
fn mean_longitude_row_matches_exact_impulse() {
    for (name, c) in test_orbits() {
        let n = c.to_nonsingular().unwrap();
        let row = mean_longitude_row(&n, MU).unwrap();
        let l0 = mean_longitude(&n).unwrap();
        let scale = row.iter().fold(0.0f64, |m, x| m.max(x.abs()));
        let dvs = 1e-3;
        for axis in 0..3 {
            let l = |sign: f64| {
                let mut dv = Vector3::zeros();
                dv[axis] = sign * dvs;
                l0 + wrap_pi(mean_longitude(&kicked(&n, dv)).unwrap() - l0)
            };
            let fd = (l(1.0) - l(-1.0)) / (2.0 * dvs);
            let tol = 1e-6 * scale + 64.0 * f64::EPSILON * 8.0 / dvs;
            assert!(
                (fd - row[axis]).abs() <= tol,
                "{name}: dl/ddv[{axis}] = {:e}, finite difference {fd:e}",
                row[axis]
            );
        }
    }
}

/// Every column of the horizon's B against the exact flight: a small impulse at burn j, Kepler
/// coasts to the last burn slot, and the mean longitude there carried to the frozen orbit's end
/// time at the reached mean motion (the fixed-time phase the row predicts).
#[test]
fn horizon_rows_match_exact_flight() {
    let spacing = 45.0 * DEG;
    for (name, c) in test_orbits() {
        let n = c.to_nonsingular().unwrap();
        let revolutions = 2;
        let h = horizon_matrix(&n, spacing, revolutions, MU).unwrap();
        let one = control_matrix(&n, spacing, MU).unwrap();
        let per_orbit = one.ncols() / 3;
        assert_eq!(h.b.ncols(), 3 * per_orbit * revolutions);
        for j in 0..h.longitudes.len() {
            let at = 3 * (j % per_orbit);
            for row in 0..PHASE_ROW {
                for k in 0..3 {
                    assert_eq!(h.b[(row, 3 * j + k)], one[(row, at + k)], "{name}");
                }
            }
        }
        let t_f = h.duration();
        let phase_at_end = |j: usize, dv: Vector3<f64>| {
            let (_, before) = propagate_to_true_longitude(&n, h.longitudes[j], MU).unwrap();
            let after = kicked(&before.with_lambda(h.longitudes[j]), dv);
            // Coast slot by slot, as the flight does, each coast shorter than a period.
            let (mut s, mut t) = (after, h.times[j]);
            for &lambda in &h.longitudes[j + 1..] {
                let (dt, next) = propagate_to_true_longitude(&s, lambda, MU).unwrap();
                s = next.with_lambda(lambda);
                t += dt;
            }
            mean_longitude(&s).unwrap() + s.mean_motion(MU) * (t_f - t)
        };
        for j in [0, per_orbit / 2, per_orbit + 1, h.longitudes.len() - 1] {
            let scale = (0..3)
                .map(|k| h.b[(PHASE_ROW, 3 * j + k)].abs())
                .fold(0.0, f64::max);
            for axis in 0..3 {
                let dvs = 1e-3;
                let mut dv = Vector3::zeros();
                dv[axis] = dvs;
                let fd = (phase_at_end(j, dv) - phase_at_end(j, -dv)) / (2.0 * dvs);
                let b = h.b[(PHASE_ROW, 3 * j + axis)];
                assert!(
                    (fd - b).abs() <= 1e-5 * scale + 1e-9,
                    "{name}: burn {j} axis {axis}: B = {b:e}, exact {fd:e}"
                );
            }
        }
    }
}

/// A circular equatorial GEO start at true longitude 0, and the same orbit as a virtual target
/// `dlambda` (rad) ahead in mean longitude.
fn relocation(dlambda: f64) -> (CartesianState, TargetElements) {
    let c = ClassicalElements::new(A_GEO, 0.0, 0.0, 0.0, 0.0, 0.0).unwrap();
    let initial = CartesianState::from_classical(&c, MU).unwrap();
    let l0 = mean_longitude(&c.to_nonsingular().unwrap()).unwrap();
    let target = TargetElements::from_classical(A_GEO, 0.0, 0.0, 0.0, 0.0)
        .unwrap()
        .with_mean_longitude(l0 + dlambda)
        .unwrap();
    (initial, target)
}

fn fly(
    initial: &CartesianState,
    target: &TargetElements,
    revolutions: usize,
    strategy: Strategy,
    kind: SolverKind,
) -> Plan {
    let cfg = PlanConfig::new(5.0 * DEG, revolutions)
        .with_strategy(strategy)
        .with_solver(kind);
    plan(initial, target, &cfg).unwrap()
}

/// The two-burn drift formula: a tangential burn n da / 2 starts a drift of -3 n da / (2 a) per
/// second, an equal burn stops it after T, so dv = 2 a |dlambda| / (3 T).
fn drift_formula(dlambda: f64, t: f64) -> f64 {
    2.0 * A_GEO * dlambda.abs() / (3.0 * t)
}

/// The three relocations of issue 13 (two-body, circular equatorial GEO, 5 deg spacing).
const RELOCATIONS: [(f64, usize); 3] = [(10.0, 10), (-3.0, 3), (1.0, 7)];

/// Each relocation costs within 1% of the drift formula, or below it, with T the plan's horizon
/// (start to the last burn). Below is allowed, because the formula is the linear drift of a
/// two-burn transfer: the exact mean motion n(a + da) - n(a) grows faster than linearly as da goes
/// down, so a relocation eastward (dlambda > 0, a lowered) drifts faster than the formula for the
/// same da, and the optimal plan, solved and shot on the exact trajectory, pays less. It can also
/// be above: its first burn comes one slot (5 deg) after the start, so it drifts for
/// T (1 - 1 / (72 R)), and westward the nonlinearity works against it.
#[test]
fn relocations_cost_the_drift_formula() {
    for (dlambda_deg, revolutions) in RELOCATIONS {
        let dlambda = dlambda_deg * DEG;
        let (initial, target) = relocation(dlambda);
        let p = fly(
            &initial,
            &target,
            revolutions,
            Strategy::Shooting,
            SolverKind::Structured,
        );
        let formula = drift_formula(dlambda, p.final_time);
        let ratio = p.total_dv() / formula;
        println!(
            "{dlambda_deg:+} deg in {revolutions} rev: {:.6} m/s, formula {formula:.6} m/s, ratio {ratio:.6}, T {:.1} s",
            p.total_dv(),
            p.final_time
        );
        assert!(ratio <= 1.01, "{dlambda_deg} deg: ratio {ratio}");
        let phase = p.final_phase_error().unwrap().unwrap();
        assert!(
            phase.abs() < 1e-6 * DEG,
            "{dlambda_deg} deg: phase error {:e} deg",
            phase.to_degrees()
        );
        assert!(p.converged(), "{dlambda_deg} deg");
    }
}

#[test]
fn feedback_relocations_reach_the_phase() {
    for (dlambda_deg, revolutions) in RELOCATIONS {
        let (initial, target) = relocation(dlambda_deg * DEG);
        let p = fly(
            &initial,
            &target,
            revolutions,
            Strategy::Feedback,
            SolverKind::Structured,
        );
        let phase = p.final_phase_error().unwrap().unwrap();
        println!(
            "feedback {dlambda_deg:+} deg in {revolutions} rev: {:.6} m/s, phase error {:e} deg",
            p.total_dv(),
            phase.to_degrees()
        );
        assert!(phase.abs() < 1e-3 * DEG, "{dlambda_deg} deg: {phase:e} rad");
        assert_eq!(p.revolutions.len(), revolutions);
        assert_eq!(p.burns.len(), 72 * revolutions);
    }
}

/// e 0 -> 2e-4, i 0 -> 0.05 deg and +0.5 deg of phase in 2 revolutions, by shooting: every error
/// within the shooting tolerance (1 mm in a, 1e-12 in xi, eta, zeta, psi and in l, rad).
#[test]
fn combined_change_reaches_every_element() {
    let c = ClassicalElements::new(A_GEO, 0.0, 0.0, 0.0, 0.0, 0.0).unwrap();
    let initial = CartesianState::from_classical(&c, MU).unwrap();
    let l0 = mean_longitude(&c.to_nonsingular().unwrap()).unwrap();
    let target = TargetElements::from_classical(A_GEO, 2e-4, 0.05 * DEG, 0.0, 0.0)
        .unwrap()
        .with_mean_longitude(l0 + 0.5 * DEG)
        .unwrap();
    let p = fly(
        &initial,
        &target,
        2,
        Strategy::Shooting,
        SolverKind::Structured,
    );
    let tol = PlanConfig::new(5.0 * DEG, 2).shooting;
    let e = p.final_error_nonsingular();
    let phase = p.final_phase_error().unwrap().unwrap();
    println!(
        "combined: {:.6} m/s, errors {e:?}, phase {phase:e} rad",
        p.total_dv()
    );
    assert!(e[0].abs() < tol.tol_a, "a: {e:?}");
    assert!(e[1..].iter().all(|x| x.abs() < tol.tol_elements), "{e:?}");
    assert!(phase.abs() < tol.tol_elements, "phase {phase:e}");
}

/// Both back ends plan every case to the same cost (1e-8 relative), each solve certified to a
/// relative gap of 1e-9 or less.
#[test]
fn back_ends_agree_with_a_phase_target() {
    let mut cases: Vec<(f64, usize)> = RELOCATIONS.to_vec();
    cases.push((0.5, 2));
    for (dlambda_deg, revolutions) in cases {
        let (initial, target) = relocation(dlambda_deg * DEG);
        for strategy in [Strategy::Shooting, Strategy::Feedback] {
            let run = |kind| fly(&initial, &target, revolutions, strategy, kind);
            let (a, b) = (run(SolverKind::Structured), run(SolverKind::Clarabel));
            let (ta, tb) = (a.total_dv(), b.total_dv());
            assert!(
                (ta - tb).abs() <= 1e-8 * tb,
                "{dlambda_deg} deg {strategy:?}: {ta} vs {tb}"
            );
            // Each revolution carries the gap of the horizon solve that planned it (see
            // `plan::flight` horizon docs), measured here against the plan's total. Both back ends
            // certify 1e-9 (Clarabel re-solves tighter when its first stop certifies less: 2.3e-9
            // on the third horizon of the +10 deg feedback plan at its first stop).
            for p in [&a, &b] {
                let total = p.total_dv();
                for r in &p.revolutions {
                    assert!(
                        r.solution.gap() <= 1e-9 * total,
                        "{dlambda_deg} deg {strategy:?} rev {}: gap {:e} of {total}",
                        r.revolution,
                        r.solution.gap()
                    );
                }
            }
        }
    }
}

/// At few revolutions the optimum is below the drift formula, not above it as the late first burn
/// (one slot, 5 deg, after the start) would suggest: over one revolution, +0.2 deg costs 0.1% less
/// than 2 a |dlambda| / (3 T), and 1.5% less than the formula over the time between its two burns.
/// The formula counts only the drift of a; the optimal two burns also carry radial components,
/// whose impulsive change of mean longitude (-2 / (n a) per m/s on a circular orbit, Eq 62 through
/// `mean_longitude_row`) does part of the work.
#[test]
fn one_revolution_relocation_is_below_the_formula() {
    let dlambda = 0.2 * DEG;
    let (initial, target) = relocation(dlambda);
    let p = fly(
        &initial,
        &target,
        1,
        Strategy::Shooting,
        SolverKind::Structured,
    );
    let ratio = p.total_dv() / drift_formula(dlambda, p.final_time);
    let active: Vec<_> = p
        .burns
        .iter()
        .filter(|b| b.magnitude() > 1e-6 * p.total_dv())
        .collect();
    let drift = p.final_time - active[0].t;
    let ratio_drift = p.total_dv() / drift_formula(dlambda, drift);
    println!("one revolution: ratio {ratio:.6} to T, {ratio_drift:.6} to the drift time");
    assert!(ratio < 1.0 && ratio_drift < 0.99, "{ratio} {ratio_drift}");
    assert_eq!(active.len(), 2);
    for b in active {
        let [r, i, _] = b.dv_local.to_array();
        // Inward radial burns: each raises l at once (dl/ddv_r = -2 / (n a) < 0).
        assert!(r < -0.05 * i.abs(), "burn {}: {r} {i}", b.index);
    }
}

/// Without a phase target, the plan is the five-element plan: the same for a target whose phase
/// was given and then removed.
#[test]
fn a_phase_free_target_is_the_five_element_target() {
    let s = paper_example(3).unwrap();
    let init = CartesianState::from_classical(&s.initial, MU).unwrap();
    let target = s.target_elements().unwrap();
    let removed = target.with_true_longitude(1.0).unwrap().without_phase();
    assert_eq!(removed, target);
    assert_eq!(target.mean_longitude(), None);
    let cfg = PlanConfig::new(s.burn_spacing, s.revolutions);
    let p = plan(&init, &target, &cfg).unwrap();
    assert_eq!(p.final_phase_error().unwrap(), None);
}

/// Examples 1-3 on `main` before the phase row (commit 43b4c90), feedback and shooting over the
/// examples' revolutions, both back ends: the bits of the total dv, of the total lower bound, and
/// a fingerprint of the final elements (the bits of a, xi and lambda, xor-ed). Pinned again when
/// the two-body flight began to carry the orbit across the slots between burns (issue #19): that
/// moved the plans that have such slots by round-off (the later solves see the flown state). And
/// pinned again when the structured solver's end game became a Newton polish of the active burns
/// (issue #19): the six structured entries moved, by at most 3.9e-12 relative except Example 3's
/// shooting, 1.7e-10, where the shooting stopped at a final `a` error of 7e-9 m instead of 2e-8 m.
/// The polished gaps are 0 to 1e-14 (they were 1e-12). The Clarabel entries did not move. And
/// once more when the coarse grids that seed the structured solver were loosened to 1e-1 and 1e-4
/// (issue #19): only Example 3's structured feedback moved, its cost and bound down by 3.0e-13
/// relative (a different working set on one orbit, the same certified optimum). And when the
/// structured solver's certificate stopped spreading a round-off correction over the burns that
/// do not fire (`finish_on_support`; they are now exactly zero): Example 2's feedback moved in
/// its final elements only (the fingerprint; dv and bound kept their bits), Example 3's feedback
/// by 1.7e-13 and its shooting by 1.4e-14 relative.
const EXAMPLE_BITS: [(u32, Strategy, SolverKind, [u64; 3]); 12] = [
    (
        1,
        Strategy::Feedback,
        SolverKind::Structured,
        [0x3fab79046c256e30, 0x3fab79046c256784, 0xbd5d21af1738fd7e],
    ),
    (
        1,
        Strategy::Feedback,
        SolverKind::Clarabel,
        [0x3fab79046c285006, 0x3fab79046c2524f7, 0x3c9c685bd3885990],
    ),
    (
        1,
        Strategy::Shooting,
        SolverKind::Structured,
        [0x3fab79051c2ac291, 0x3fab79051c2aba75, 0x3d2ac08cdbe2eb0c],
    ),
    (
        1,
        Strategy::Shooting,
        SolverKind::Clarabel,
        [0x3fab79051c39311d, 0x3fab79051c2e2619, 0xbd620123c9b2a4f5],
    ),
    (
        2,
        Strategy::Feedback,
        SolverKind::Structured,
        [0x402ee70ba8cd5c90, 0x402ee70ba8cd5c30, 0x3d849da75c678b64],
    ),
    (
        2,
        Strategy::Feedback,
        SolverKind::Clarabel,
        [0x402ee70ba8cdebdc, 0x402ee70ba8cccf43, 0x3d66a7100ff2a543],
    ),
    (
        2,
        Strategy::Shooting,
        SolverKind::Structured,
        [0x402eb57957052928, 0x402eb57957052928, 0xbd06c380609dd505],
    ),
    (
        2,
        Strategy::Shooting,
        SolverKind::Clarabel,
        [0x402eb5795705c162, 0x402eb5795704b4db, 0xbd053c7f99f199a0],
    ),
    (
        3,
        Strategy::Feedback,
        SolverKind::Structured,
        [0x4030d40702716d29, 0x4030d40702716d01, 0x3efec6a8d782fe34],
    ),
    (
        3,
        Strategy::Feedback,
        SolverKind::Clarabel,
        [0x4030d407028736a7, 0x4030d40702730d00, 0x3efec6a8e87d1871],
    ),
    (
        3,
        Strategy::Shooting,
        SolverKind::Structured,
        [0x4030c3daa50c3d0c, 0x4030c3daa50c3d0c, 0x3efec6a8d79f0220],
    ),
    (
        3,
        Strategy::Shooting,
        SolverKind::Clarabel,
        [0x4030c3daa5223c60, 0x4030c3daa515a537, 0x3efec6a8e860f79b],
    ),
];

/// Without a phase target every five-element result is what it was, bit for bit.
#[test]
fn examples_are_unchanged_bit_for_bit() {
    for (k, strategy, kind, bits) in EXAMPLE_BITS {
        let s = paper_example(k).unwrap();
        let init = CartesianState::from_classical(&s.initial, MU).unwrap();
        let target = s.target_elements().unwrap();
        let cfg = PlanConfig::new(s.burn_spacing, s.revolutions)
            .with_strategy(strategy)
            .with_solver(kind);
        let p = plan(&init, &target, &cfg).unwrap();
        let e = p.final_elements.to_array();
        let got = [
            p.total_dv().to_bits(),
            p.total_lower_bound().to_bits(),
            e[0].to_bits() ^ e[1].to_bits() ^ e[5].to_bits(),
        ];
        assert_eq!(got, bits, "example {k} {strategy:?} {kind:?}");
    }
}

#[test]
fn a_phase_plan_takes_its_warm_start_in_the_horizons_first_solve() {
    use core::ops::ControlFlow;
    use nsel::plan::{RevolutionReport, TwoBody, plan_with, plan_with_warm_start};
    fn go(_: &RevolutionReport) -> ControlFlow<()> {
        ControlFlow::Continue(())
    }
    let (initial, target) = relocation(1.0 * DEG);
    let cfg = PlanConfig::new(5.0 * DEG, 7).with_strategy(Strategy::Shooting);
    let dynamics = TwoBody { mu: cfg.mu };
    let cold = plan_with(&initial, &target, &cfg, &dynamics, &mut go).unwrap();
    // Zero is the cold start, bit for bit.
    let zero = plan_with_warm_start(&initial, &target, &cfg, &dynamics, [0.0; 6], &mut go).unwrap();
    assert_eq!(zero.burns, cold.burns);
    // A phase entry moves the first command, so the iteration changes, and reaches the same
    // target at the same cost.
    let warm = [0.0, 0.0, 0.0, 0.0, 0.0, 1e-3];
    let moved = plan_with_warm_start(&initial, &target, &cfg, &dynamics, warm, &mut go).unwrap();
    assert_ne!(moved.burns, cold.burns);
    let phase = target
        .phase_error(&moved.final_elements, moved.final_time, MU)
        .unwrap()
        .unwrap();
    assert!(phase.abs() < cfg.shooting.tol_elements, "{phase:e}");
    assert!((moved.total_dv() - cold.total_dv()).abs() <= 1e-6 * cold.total_dv());
}
