//! [`LimitedProblem`]: an [`ImpulseProblem`] under [`Limits`], and its dispatch to the back ends.

use alloc::vec::Vec;

use nalgebra::{DMatrix, SVector};

use super::{Limits, OpenSlots, min_feasible_cap_of};
use crate::plan::problem::{ImpulseProblem, ImpulseSolution};
use crate::plan::solve::{SolverKind, SolverOptions, solve};
use crate::plan::structured::capped::{certify_capped, solve_capped};
use crate::plan::structured::solve_structured;
use crate::{Error, LimitEvidence, Result, SolverStatus};

/// Largest relative violation of a limit a plan may show (round-off of the projection onto
/// `B dv = de`).
pub const LIMIT_TOLERANCE: f64 = 1e-9;

/// The impulse problem of Eq (92) under operational limits: B reduced to the open burns, with the
/// forbidden axes zeroed, and the caps carried to the back end. Solutions are reported over all
/// N burns (zero on closed slots).
#[derive(Debug, Clone)]
pub struct LimitedProblem<const M: usize = 5> {
    problem: ImpulseProblem<M>,
    limits: Limits,
    /// The burns of the full problem that are open, in order (all of them without windows).
    open: Vec<usize>,
    /// N of the full problem.
    burns: usize,
    /// The windows that closed slots and are blamed when the open burns cannot make the change
    /// (`windows_deg` or `windows_utc`; see [`LimitedProblem::new`]).
    window_limit: &'static str,
}

impl<const M: usize> LimitedProblem<M> {
    /// The problem `B dv = de` (B: M x 3N, caller's units) under `limits`, with `slots` telling
    /// which burns the windows leave open (`None`: all open; see [`Limits::open_slots`]), and the
    /// tolerance of [`ImpulseProblem::with_tolerance`]. With [`Limits::NONE`] and every slot open
    /// the problem is built from B itself, so every result is the unlimited one, bit for bit.
    ///
    /// # Errors
    /// As [`ImpulseProblem::with_tolerance`], and [`Limits::validate`]'s; [`Error::Dimension`]
    /// if `slots` is not one slot per burn; [`Error::Limited`] naming `axes`, `windows_deg` or
    /// `windows_utc` when the open burns or the allowed axes cannot move an element that must
    /// change: the axes if they alone (every slot open) cannot, else the time windows if the
    /// longitude windows alone could, else the longitude windows.
    pub fn new(
        b: &DMatrix<f64>,
        de: &SVector<f64, M>,
        negligible: &SVector<f64, M>,
        limits: &Limits,
        slots: Option<&OpenSlots>,
    ) -> Result<Self> {
        limits.validate()?;
        let burns = b.ncols() / 3;
        if let Some(o) = slots
            && o.len() != burns
        {
            return Err(Error::Dimension {
                what: "open slots (one per burn)",
                expected: burns,
                got: o.len(),
            });
        }
        let open: Vec<usize> = (0..burns)
            .filter(|&j| slots.is_none_or(|o| o.is_open(j)))
            .collect();
        let restricted = open.len() < burns || !limits.axes.is_all();
        let window_limit = slots.map_or("windows_deg", |o| {
            window_limit(o, b, de, negligible, limits)
        });
        if !restricted {
            return Ok(Self {
                problem: ImpulseProblem::with_tolerance(b, de, negligible)?,
                limits: *limits,
                open,
                burns,
                window_limit,
            });
        }
        if open.is_empty() {
            return Err(range_limited(window_limit, 1.0));
        }
        let reduced = reduce(b, &open, limits);
        let problem = ImpulseProblem::with_tolerance(&reduced, de, negligible)
            .map_err(|e| range_error(e, b, de, negligible, limits, window_limit))?;
        Ok(Self {
            problem,
            limits: *limits,
            open,
            burns,
            window_limit,
        })
    }

    /// The limited (reduced) problem the back ends see.
    pub fn problem(&self) -> &ImpulseProblem<M> {
        &self.problem
    }

    /// The limits.
    pub fn limits(&self) -> &Limits {
        &self.limits
    }

    /// The open burns, indices into the full problem.
    pub fn open_burns(&self) -> &[usize] {
        &self.open
    }

    /// As [`ImpulseProblem::update_de`] (the shooting iteration).
    ///
    /// # Errors
    /// As [`ImpulseProblem::update_de`].
    pub fn update_de(&mut self, de: &SVector<f64, M>, negligible: &SVector<f64, M>) -> Result<()> {
        self.problem.update_de(de, negligible)
    }

    /// Solves with the chosen back end (see [`crate::plan::limits`]). Without limits this is
    /// [`solve`] on the original problem. The structured solver handles axes and windows (an
    /// unlimited problem on the reduced B) and the per-burn cap
    /// ([`crate::plan::structured::capped`]); per-axis caps always go to Clarabel, since they
    /// make the dual's burn terms depend on more than `||B_j^T p||` (see there).
    ///
    /// # Errors
    /// [`Error::Limited`] when the limits make the change infeasible: naming
    /// `max_dv_per_burn_m_s` with the smallest feasible cap and a dual ray, `axes` or
    /// `windows_deg` when the change is outside the allowed burns' range, `axis_max_m_s` with
    /// Clarabel's status; [`Error::SolverSetup`] for per-axis caps in a build without Clarabel;
    /// otherwise as [`solve`].
    pub fn solve(
        &self,
        options: &SolverOptions,
        warm_start: Option<&[f64]>,
    ) -> Result<ImpulseSolution> {
        if self.limits.is_none() {
            return solve(&self.problem, options, warm_start);
        }
        self.check_feasible()?;
        let axis_caps = self.limits.has_axis_caps();
        let solution = match (options.kind, self.limits.max_dv_per_burn, axis_caps) {
            (SolverKind::Structured, None, false) => {
                solve_structured(&self.problem, &options.structured, warm_start)?
            }
            // A cap that the unlimited optimum keeps does not bind: that optimum is the capped
            // one, and its certificate (a lower bound of the unlimited problem) bounds the
            // capped problem too. Otherwise the capped dual.
            (SolverKind::Structured, Some(u), false) => {
                let free = solve_structured(&self.problem, &options.structured, warm_start)?;
                let within = free
                    .dv
                    .iter()
                    .all(|d| crate::math::sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]) <= u);
                if within {
                    free
                } else {
                    // The barrier can stall on a large horizon with few burns at the cap
                    // (a stage that does not centre within its Newton steps); Clarabel then
                    // solves the same program, with the same capped certificate.
                    match solve_capped(&self.problem, u) {
                        Err(Error::Solver { .. }) => self.solve_clarabel(options)?,
                        other => other?,
                    }
                }
            }
            _ => self.solve_clarabel(options)?,
        };
        Ok(self.expand(solution))
    }

    /// Clarabel on the limited conic program, with the capped certificate.
    #[cfg(feature = "clarabel")]
    fn solve_clarabel(&self, options: &SolverOptions) -> Result<ImpulseSolution> {
        let program = super::conic::limited_program(&self.problem, &self.limits);
        let solved = crate::plan::clarabel_backend::solve_program(
            &self.problem,
            &program.program,
            &options.clarabel,
            |x| program.primal(x),
        );
        let (mut solution, p, z) = match solved {
            Err(Error::Infeasible { .. }) => {
                return Err(Error::Limited {
                    limit: if self.limits.has_axis_caps() {
                        "axis_max_m_s"
                    } else {
                        "max_dv_per_burn_m_s"
                    },
                    cap_m_s: None,
                    min_feasible_cap_m_s: None,
                    revolutions: None,
                    evidence: LimitEvidence::Status(SolverStatus::PrimalInfeasible),
                });
            }
            other => other?,
        };
        if self.limits.has_axis_caps() {
            self.certify_boxed(&program, &p, &z, &mut solution);
        } else if let Some(radius) = self.radius() {
            certify_capped(
                &self.problem,
                &p,
                radius / self.problem.velocity_scale(),
                &mut solution,
            );
        }
        Ok(solution)
    }

    /// The certificate with per-axis caps. For any w_j with `||w_j|| <= 1`, a plan within the
    /// caps (each burn in the set C of the box and the ball) has `(B_j^T p).v_j - ||v_j|| <=
    /// (B_j^T p - w_j).v_j <= sigma_C(B_j^T p - w_j)`, so `p.de - sum_j sigma_C(B_j^T p - w_j)`
    /// is a lower bound on its cost; `sigma_C(x) <= min(sum_k u_k |x_k|, u ||x||)` (the support
    /// functions of the box and the ball). Clarabel's multipliers of each burn's cone give w_j
    /// (`-z` of its v rows, scaled into the unit ball), which makes the bound tight at its
    /// optimum when only the box binds.
    #[cfg(feature = "clarabel")]
    fn certify_boxed(
        &self,
        program: &super::conic::LimitedProgram,
        p: &SVector<f64, M>,
        z: &[f64],
        solution: &mut ImpulseSolution,
    ) {
        let sigma = self.problem.velocity_scale();
        let b = self.problem.scaled_matrix();
        let ball = self
            .limits
            .max_dv_per_burn
            .map_or(f64::INFINITY, |u| u / sigma);
        let mut made = SVector::<f64, M>::zeros();
        let mut excess = 0.0;
        let soc_start = program.program.equality_rows.len();
        let na = program.axes.len();
        for (j, dv) in solution.dv.iter().enumerate() {
            let block = crate::plan::structured::capped::burn_block::<M>(b, j);
            made += block * nalgebra::Vector3::new(dv[0], dv[1], dv[2]) / sigma;
            let y = block.tr_mul(p);
            // On an axis without a cap the box is unbounded: w takes y there (x_k = 0), and the
            // capped axes share what is left of the unit ball.
            let mut w = nalgebra::Vector3::zeros();
            let mut free = 0.0;
            for (i, &k) in program.axes.iter().enumerate() {
                if self.limits.axis_max[k].is_none() {
                    w[k] = y[k];
                    free += y[k] * y[k];
                } else {
                    w[k] = -z[soc_start + j * (1 + na) + 1 + i];
                }
            }
            let capped_part: f64 = (0..3)
                .filter(|&k| self.limits.axis_max[k].is_some())
                .map(|k| w[k] * w[k])
                .sum::<f64>();
            let room = (1.0 - free).max(0.0);
            if capped_part > room {
                let shrink = crate::math::sqrt(room / capped_part);
                for k in (0..3).filter(|&k| self.limits.axis_max[k].is_some()) {
                    w[k] *= shrink;
                }
            }
            let x = y - w;
            let boxed: f64 = if free > 1.0 {
                f64::INFINITY
            } else {
                (0..3)
                    .filter_map(|k| self.limits.axis_max[k].map(|u| u / sigma * x[k].abs()))
                    .sum()
            };
            excess += boxed.min(ball * x.norm());
        }
        let bound = sigma * (p.dot(&made) - excess);
        if bound.is_finite() && bound > solution.lower_bound {
            solution.lower_bound = bound;
            solution.dual = p
                .component_mul(self.problem.row_scale())
                .as_slice()
                .to_vec();
        }
    }

    /// Per-axis caps, and a capped problem that the barrier cannot centre, need Clarabel.
    #[cfg(not(feature = "clarabel"))]
    fn solve_clarabel(&self, _options: &SolverOptions) -> Result<ImpulseSolution> {
        Err(Error::SolverSetup {
            message: alloc::string::String::from(
                "these limits need the Clarabel back end (feature `clarabel`): per-axis caps (axis_max_m_s), or a capped problem the structured barrier did not converge on",
            ),
        })
    }

    /// The largest `||dv_j||` any burn may have under the caps (the radius of the capped dual's
    /// burn terms, a valid bound with per-axis caps too), m/s, if any cap is set.
    fn radius(&self) -> Option<f64> {
        let boxed = self.limits.has_axis_caps().then(|| {
            crate::math::sqrt(
                (0..3)
                    .filter(|&k| self.limits.axes.contains(k))
                    .map(|k| self.limits.axis_max[k].map_or(f64::INFINITY, |u| u * u))
                    .sum(),
            )
        });
        match (self.limits.max_dv_per_burn, boxed) {
            (Some(u), Some(r)) => Some(u.min(r)),
            (u, r) => u.or(r),
        }
    }

    /// The range and the per-burn cap: a change outside the range of the allowed burns is
    /// [`Error::Limited`] (axes or windows), a cap below the smallest feasible one too.
    fn check_feasible(&self) -> Result<()> {
        if let Err(Error::Infeasible { residual }) = self.problem.check_reachable() {
            return Err(range_limited(self.restricting_limit(), residual));
        }
        if let Some(u) = self.limits.max_dv_per_burn {
            let min = min_feasible_cap_of(&self.problem)?;
            if u < min.lower {
                return Err(Error::Limited {
                    limit: "max_dv_per_burn_m_s",
                    cap_m_s: Some(u),
                    min_feasible_cap_m_s: Some(min.value()),
                    revolutions: None,
                    evidence: LimitEvidence::DualRay {
                        ray: min.ray,
                        bound_m_s: min.lower,
                    },
                });
            }
        }
        Ok(())
    }

    /// The limit that restricts the range: the windows if any slot is closed, else the axes.
    fn restricting_limit(&self) -> &'static str {
        if self.open.len() < self.burns {
            self.window_limit
        } else {
            "axes"
        }
    }

    /// A dual in the caller's units, in the equilibrated rows (`dual = D p'`).
    fn scaled_dual(&self, dual: &[f64]) -> SVector<f64, M> {
        let scale = self.problem.row_scale();
        SVector::from_fn(|i, _| {
            if scale[i] > 0.0 {
                dual[i] / scale[i]
            } else {
                0.0
            }
        })
    }

    /// A solution of the reduced problem over all N burns (zero on closed slots).
    fn expand(&self, mut solution: ImpulseSolution) -> ImpulseSolution {
        if self.open.len() < self.burns {
            let mut dv = alloc::vec![[0.0; 3]; self.burns];
            for (&j, d) in self.open.iter().zip(&solution.dv) {
                dv[j] = *d;
            }
            solution.dv = dv;
        }
        solution
    }

    /// The open burns' entries of a per-burn slice.
    fn pick<T: Copy>(&self, full: &[T]) -> Result<Vec<T>> {
        if full.len() != self.burns {
            return Err(Error::Dimension {
                what: "burns",
                expected: self.burns,
                got: full.len(),
            });
        }
        Ok(self.open.iter().map(|&j| full[j]).collect())
    }

    /// As [`ImpulseProblem::certify`] for burns over all N slots, with the capped certificate
    /// when a cap is set.
    ///
    /// # Errors
    /// As [`ImpulseProblem::certify`].
    pub fn certify(
        &self,
        dv: &[[f64; 3]],
        dual: &[f64],
        status: SolverStatus,
        iterations: u32,
    ) -> Result<ImpulseSolution> {
        let mut solution = self
            .problem
            .certify(&self.pick(dv)?, dual, status, iterations)?;
        if let Some(radius) = self.radius().filter(|_| !self.problem.is_trivial()) {
            let p = self.scaled_dual(dual);
            certify_capped(
                &self.problem,
                &p,
                radius / self.problem.velocity_scale(),
                &mut solution,
            );
        }
        Ok(self.expand(solution))
    }

    /// As [`ImpulseProblem::shift_along`] for burns over all N slots.
    ///
    /// # Errors
    /// As [`ImpulseProblem::shift_along`].
    pub fn shift_along(
        &self,
        dv: &[[f64; 3]],
        delta: &SVector<f64, M>,
        active: &[bool],
    ) -> Result<Vec<[f64; 3]>> {
        let shifted = self
            .problem
            .shift_along(&self.pick(dv)?, delta, &self.pick(active)?)?;
        let mut out = alloc::vec![[0.0; 3]; self.burns];
        for (&j, d) in self.open.iter().zip(shifted) {
            out[j] = d;
        }
        Ok(out)
    }

    /// Whether burns `dv` (all N) keep within the limits to [`LIMIT_TOLERANCE`].
    pub fn admits(&self, dv: &[[f64; 3]]) -> bool {
        let mut open = alloc::vec![false; self.burns];
        for &j in &self.open {
            open[j] = true;
        }
        self.limits.violation(dv, &open) <= LIMIT_TOLERANCE
    }
}

/// B reduced to the open burns, with the forbidden axes' columns zeroed.
fn reduce(b: &DMatrix<f64>, open: &[usize], limits: &Limits) -> DMatrix<f64> {
    let m = b.nrows();
    let mut out = DMatrix::zeros(m, 3 * open.len());
    for (i, &j) in open.iter().enumerate() {
        for k in (0..3).filter(|&k| limits.axes.contains(k)) {
            out.column_mut(3 * i + k).copy_from(&b.column(3 * j + k));
        }
    }
    out
}

/// The change is outside the range of the allowed burns, because of `limit`.
fn range_limited(limit: &'static str, residual: f64) -> Error {
    Error::Limited {
        limit,
        cap_m_s: None,
        min_feasible_cap_m_s: None,
        revolutions: None,
        evidence: LimitEvidence::Range { residual },
    }
}

/// Whether the burns `open` (with the allowed axes) can make the change `de`.
fn reaches<const M: usize>(
    b: &DMatrix<f64>,
    open: &[usize],
    de: &SVector<f64, M>,
    negligible: &SVector<f64, M>,
    limits: &Limits,
) -> bool {
    !open.is_empty()
        && ImpulseProblem::with_tolerance(&reduce(b, open, limits), de, negligible)
            .and_then(|p| p.check_reachable())
            .is_ok()
}

/// The windows to blame for slots that are closed: the kind that alone closes slots, or when
/// both do, the time windows if the longitude windows alone would let the burns make `de`.
fn window_limit<const M: usize>(
    open: &OpenSlots,
    b: &DMatrix<f64>,
    de: &SVector<f64, M>,
    negligible: &SVector<f64, M>,
    limits: &Limits,
) -> &'static str {
    match open.closed_by() {
        (false, true) => "windows_utc",
        (true, true) => {
            let in_longitude: Vec<usize> = open.open_in_longitude().collect();
            if reaches(b, &in_longitude, de, negligible, limits) {
                "windows_utc"
            } else {
                "windows_deg"
            }
        }
        _ => "windows_deg",
    }
}

/// An unreachable element of the reduced problem, named by the limit that causes it: the axes if
/// they alone (every slot open) already cannot move it, the windows (`window_limit`) otherwise.
fn range_error<const M: usize>(
    error: Error,
    b: &DMatrix<f64>,
    de: &SVector<f64, M>,
    negligible: &SVector<f64, M>,
    limits: &Limits,
    window_limit: &'static str,
) -> Error {
    let Error::Unreachable { .. } = error else {
        return error;
    };
    let all: Vec<usize> = (0..b.ncols() / 3).collect();
    let axes_only = ImpulseProblem::with_tolerance(&reduce(b, &all, limits), de, negligible);
    range_limited(
        if axes_only.is_err() {
            "axes"
        } else {
            window_limit
        },
        1.0,
    )
}
