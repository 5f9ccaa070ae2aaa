//! The seeded randomized sweep of issue 17 ("Acceptance"): random orbits from LEO to beyond GEO,
//! small and large changes, 2 to 72 burns per orbit, feedback and shooting over 1 to 3
//! revolutions, each case planned with both back ends. Every plan meets its invariants or is a
//! typed error; the structured solver never fails where Clarabel succeeds; single-solve plans cost
//! the same with both to 1e-8 relative.
mod common;

use std::f64::consts::TAU;

use common::invariants::{check_plan, is_plan_error};
use nsel::plan::{Plan, PlanConfig, SolverKind, Strategy, TargetElements, plan};
use nsel::{CartesianState, ClassicalElements, Error, MU_EARTH};

/// The sweep's seed; case k draws from its own stream, so a case is reproduced from its id.
const SEED: u64 = 0x006e_7365_6c2d_3137;
/// Number of cases (each planned twice).
const CASES: usize = 300;
/// Largest duality gap of a plan's solves, relative to their cost: the structured solver's
/// certificate, and Clarabel's (whose own tolerance is 1e-10 on its internally scaled problem;
/// nsel's recomputed certificate of it is accepted to `ALMOST_SOLVED_ACCEPT`).
const GAP: [f64; 2] = [1e-9, nsel::plan::clarabel_backend::ALMOST_SOLVED_ACCEPT];
/// Agreement of the two back ends on the cost of a single-solve plan, relative.
const AGREEMENT: f64 = 1e-8;
/// Lowest perigee radius of the drawn orbits, m (200 km above the Earth's equatorial radius).
const PERIGEE: f64 = 6_578e3;
const DEG: f64 = std::f64::consts::PI / 180.0;

/// splitmix64 (Steele, Lea and Flood 2014): a small, good, dependency-free generator.
struct SplitMix64(u64);

impl SplitMix64 {
    fn next(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9e37_79b9_7f4a_7c15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
        z ^ (z >> 31)
    }

    /// Uniform in [0, 1).
    fn unit(&mut self) -> f64 {
        (self.next() >> 11) as f64 / (1u64 << 53) as f64
    }

    fn range(&mut self, lo: f64, hi: f64) -> f64 {
        lo + (hi - lo) * self.unit()
    }

    /// Uniform in [-hi, hi).
    fn signed(&mut self, hi: f64) -> f64 {
        self.range(-hi, hi)
    }

    fn below(&mut self, n: u64) -> u64 {
        self.next() % n
    }
}

/// One drawn case: the start, the target and the settings (with the structured solver).
struct Case {
    initial: ClassicalElements,
    target: TargetElements,
    config: PlanConfig,
}

/// Case `id`: a from 7000 to 45000 km (log-uniform), e 0 to 0.3 with the perigee above 200 km
/// altitude, i 0 to 100 deg, angles anywhere; a small (station-keeping) or large (transfer)
/// change; N = 2..=72 burns per orbit; either strategy; 1 to 3 revolutions.
fn case(id: usize) -> Case {
    let mut rng = SplitMix64(SEED ^ (id as u64).wrapping_mul(0xd1b5_4a32_d192_ed03));
    let a = 7_000e3 * (45_000.0f64 / 7_000.0).powf(rng.unit());
    let e = rng.range(0.0, 0.3f64.min(1.0 - PERIGEE / a));
    let initial = ClassicalElements::new(
        a,
        e,
        rng.range(0.0, 100.0) * DEG,
        rng.range(0.0, 360.0) * DEG,
        rng.range(0.0, 360.0) * DEG,
        rng.range(0.0, 360.0) * DEG,
    )
    .expect("a drawn orbit is valid");
    let [da, de, di, dnode, dargp] = if rng.below(2) == 0 {
        [
            rng.signed(10e3),
            rng.signed(1e-3),
            rng.signed(0.1),
            rng.signed(0.5),
            rng.signed(0.5),
        ]
    } else {
        [
            rng.signed(0.2 * a),
            rng.signed(0.1),
            rng.signed(10.0),
            rng.signed(30.0),
            rng.signed(30.0),
        ]
    };
    let a_t = (a + da).max(PERIGEE);
    let e_t = (e + de).clamp(0.0, 0.3f64.min(1.0 - PERIGEE / a_t));
    let i_t = (initial.i + di * DEG).abs();
    let target = TargetElements::from_classical(
        a_t,
        e_t,
        i_t,
        initial.raan + dnode * DEG,
        initial.argp + dargp * DEG,
    )
    .expect("a drawn target is valid");
    let n = 2 + rng.below(71);
    let config = PlanConfig::new(TAU / n as f64, 1 + rng.below(3) as usize)
        .with_strategy(Strategy::ALL[rng.below(2) as usize]);
    Case {
        initial,
        target,
        config,
    }
}

/// Checks one back end's outcome: a plan meeting its invariants with gaps within [`GAP`], or a typed
/// planner error.
fn check_outcome(
    initial: &CartesianState,
    config: &PlanConfig,
    outcome: &Result<Plan, Error>,
) -> Result<(), String> {
    match outcome {
        Ok(p) => {
            check_plan(initial, config, p)?;
            let limit = GAP[usize::from(config.solver.kind == SolverKind::Clarabel)];
            for r in &p.revolutions {
                let gap = r.solution.relative_gap();
                if gap > limit {
                    return Err(format!("revolution {}: relative gap {gap:e}", r.revolution));
                }
            }
            Ok(())
        }
        Err(e) if is_plan_error(e) => Ok(()),
        Err(e) => Err(format!("unexpected error {e:?}")),
    }
}

/// Runs case `id` with both back ends; returns every broken rule, and the outcome for the tally.
fn run(id: usize) -> (Vec<String>, &'static str) {
    let Case {
        initial,
        target,
        config,
    } = case(id);
    let state = CartesianState::from_classical(&initial, MU_EARTH).expect("a valid state");
    let mut broken = Vec::new();
    let mut outcomes = Vec::new();
    for solver in [SolverKind::Structured, SolverKind::Clarabel] {
        let config = config.with_solver(solver);
        let outcome = plan(&state, &target, &config);
        if let Err(e) = check_outcome(&state, &config, &outcome) {
            broken.push(format!("{solver}: {e}"));
        }
        outcomes.push(outcome);
    }
    let tally = match (&outcomes[0], &outcomes[1]) {
        (Ok(s), Ok(c)) => {
            if config.revolutions == 1 && config.strategy == Strategy::Feedback {
                let (s, c) = (s.total_dv(), c.total_dv());
                if (s - c).abs() > AGREEMENT * c.max(f64::MIN_POSITIVE) {
                    broken.push(format!("costs differ: structured {s:e}, clarabel {c:e}"));
                }
            }
            "both planned"
        }
        (Err(e), Ok(_)) => {
            broken.push(format!("structured fails where clarabel succeeds: {e}"));
            "structured failed only"
        }
        (Ok(_), Err(e)) => {
            // Allowed (the reference is not the default), but worth seeing.
            println!("case {id}: clarabel fails where structured succeeds: {e}");
            "clarabel failed only"
        }
        (Err(_), Err(_)) => "both failed",
    };
    if !broken.is_empty() {
        let Case {
            initial,
            target,
            config,
        } = case(id);
        broken.insert(
            0,
            format!("case {id}: {initial:?} -> {target:?}, {config:?}"),
        );
    }
    (broken, tally)
}

/// Runs the given cases; fails listing every broken rule.
fn sweep(ids: impl Iterator<Item = usize>) {
    let mut failures = Vec::new();
    let mut tally = std::collections::BTreeMap::new();
    let mut count = 0;
    for id in ids {
        let (broken, outcome) = run(id);
        *tally.entry(outcome).or_insert(0) += 1;
        failures.extend(broken);
        count += 1;
    }
    println!("sweep of {count} cases: {tally:?}");
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}

/// Every case. Cases 15, 26, 56, 70, 81, 91, 97, 119, 148, 151, 162, 166, 172, 174, 209, 250,
/// 258, 286 and 289 once found structured shooting cycling between two near-optimal splits where
/// Clarabel converged (fixed by continuing along the active burns); case 189 a Clarabel
/// certificate of 1.06e-9.
#[test]
fn randomized_sweep_of_both_back_ends() {
    sweep(0..CASES);
}
