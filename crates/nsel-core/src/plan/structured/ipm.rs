//! The primal-dual interior-point method on a restricted SOCP (Nesterov-Todd scaling, Mehrotra
//! predictor-corrector), whose Newton systems are the M x M normal equations of [`super::kkt`].

use alloc::vec::Vec;

use nalgebra::{Cholesky, Const, SMatrix, SVector, Vector3, Vector4};

use super::kkt::{PACKED_MAX, gram, normal_factor, unpack};
use super::polish::{NEWTON_BUDGET, polish, worth_polishing};
use super::soc::{Scaling, cone_step, det, jordan, jordan_solve, lift, tail};
use super::working_set::{Member, Restricted, Restriction, regularize};
use crate::{Error, Result, SolverStatus};

/// Fraction of the step to the cone boundary taken by the interior-point method.
pub(super) const STEP_FRACTION: f64 = 0.99;
/// A numerical failure of the interior-point method within this factor of its tolerances ends
/// it at the current iterate instead of failing the solve.
pub(super) const NEAR_CONVERGED: f64 = 10.0;
/// Largest primal residual (equilibrated rows, de' of unit max-norm) with which a stalled end game
/// is accepted for the polish of the active burns to finish.
pub(super) const POLISHABLE: f64 = 1e-6;
/// Iterative-refinement passes of each interior-point Newton solve.
pub(super) const REFINEMENTS: usize = 4;

/// Stopping rule of the interior-point method.
#[derive(Debug, Clone, Copy)]
pub(super) struct Tolerance {
    /// Duality gap relative to the cost.
    pub(super) gap: f64,
    /// `||B_S v - de'||_inf`.
    pub(super) feas: f64,
    /// Iteration cap.
    pub(super) max_iter: u32,
    /// Whether the Newton polish of [`super::polish`] may end the solve.
    pub(super) polish: bool,
}

/// Iterate and scratch of one member in the interior-point method.
#[derive(Debug, Clone, Copy)]
pub(super) struct ConeIterate {
    /// Primal (t, v).
    pub(super) x: Vector4<f64>,
    /// Dual slack `(1, -block^T p)`.
    pub(super) s: Vector4<f64>,
    /// `det x`, `det s` of the current iterate.
    pub(super) det_x: f64,
    pub(super) det_s: f64,
    /// Nesterov-Todd scaling of (x, s).
    pub(super) w: Scaling,
    /// `lambda = W s = W^-1 x`.
    pub(super) lambda: Vector4<f64>,
    /// Newton direction of x.
    pub(super) dx: Vector4<f64>,
    /// Newton direction of s.
    pub(super) ds: Vector4<f64>,
}

/// Primal-dual interior-point method (Nesterov-Todd scaling, Mehrotra predictor-corrector) for
/// `min sum t_j  s.t.  sum_j block_j v_j = de, ||v_j|| <= t_j` over the members, infeasible start
/// in the primal. The dual slack `s_j = (1, -block_j^T p)` moves with p (`ds = (0, -block^T dp)`),
/// so the dual iterates stay feasible.
pub(super) struct Ipm<const M: usize> {
    pub(super) cones: Vec<ConeIterate>,
    pub(super) p: SVector<f64, M>,
    /// `de - A x`, updated with each step.
    pub(super) residual: SVector<f64, M>,
    pub(super) iterations: u32,
    /// Attempts of the Newton polish so far.
    polish_tries: u32,
    /// Newton steps the polish has left.
    newton_budget: u32,
}

impl<const M: usize> Ipm<M> {
    /// Starts from the least-norm `v` of `sum_j block_j v_j = de`, lifted into the cone interior as
    /// `x_j = (||v_j|| + delta, v_j)` with `delta` the largest `||v_j||`, and p = 0 (`s_j = e`).
    pub(super) fn new(r: &Restriction<M>) -> Result<Self> {
        let (members, de) = (r.members, &r.de);
        let q = normal_factor(regularize(unpack(&gram(members)), &r.null))?.solve(de);
        let v: Vec<Vector3<f64>> = members.iter().map(|m| m.block.tr_mul(&q)).collect();
        let delta = v
            .iter()
            .map(|vj| vj.norm())
            .fold(f64::MIN_POSITIVE, f64::max);
        let e = Vector4::new(1.0, 0.0, 0.0, 0.0);
        let cones: Vec<ConeIterate> = v
            .iter()
            .map(|vj| ConeIterate {
                x: lift(vj.norm() + delta, vj),
                s: e,
                det_x: 0.0,
                det_s: 1.0,
                w: Scaling::identity(),
                lambda: e,
                dx: Vector4::zeros(),
                ds: Vector4::zeros(),
            })
            .collect();
        Ok(Self {
            residual: residual(members, &cones, de),
            cones,
            p: SVector::zeros(),
            iterations: 0,
            polish_tries: 0,
            newton_budget: NEWTON_BUDGET,
        })
    }

    /// Iterates until the residual and the relative gap meet `tol`. A numerical failure within
    /// [`NEAR_CONVERGED`] times the tolerances ends the solve at the current iterate.
    pub(super) fn run(&mut self, r: &Restriction<M>, tol: Tolerance) -> Result<()> {
        loop {
            let gap: f64 = self.cones.iter().map(|c| c.x.dot(&c.s)).sum();
            let cost: f64 = self.cones.iter().map(|c| c.x[0]).sum();
            if self.converged(r, gap / cost, tol.gap, tol.feas) {
                return Ok(());
            }
            if worth_polishing(gap / cost, &tol, self.polish_tries) {
                self.polish_tries += 1;
                if self.adopt_polish(r, tol) {
                    return Ok(());
                }
            }
            if self.iterations >= tol.max_iter {
                return Err(Error::Solver {
                    status: SolverStatus::MaxIterations,
                });
            }
            self.iterations += 1;
            if let Err(e) = self.step(r, tol.feas, gap) {
                // The end game of a near-degenerate optimum can stall on an ill-conditioned
                // normal matrix with the gap closed but a small primal residual left: the
                // polish of the active burns (`WorkingSet::polished_primal`) removes it.
                let limit = POLISHABLE.max(NEAR_CONVERGED * tol.feas);
                return if self.converged(r, gap / cost, NEAR_CONVERGED * tol.gap, limit) {
                    Ok(())
                } else {
                    Err(e)
                };
            }
        }
    }

    /// Tries the Newton polish of the active burns ([`polish`]); on success its point replaces
    /// the iterate.
    fn adopt_polish(&mut self, r: &Restriction<M>, tol: Tolerance) -> bool {
        let x: Vec<Vector4<f64>> = self.cones.iter().map(|c| c.x).collect();
        let Some(polished) = polish(r, &x, &self.p, tol, &mut self.newton_budget) else {
            return false;
        };
        for (c, x) in self.cones.iter_mut().zip(polished.x) {
            c.x = x;
        }
        self.p = polished.p;
        self.residual = residual(r.members, &self.cones, &r.de);
        true
    }

    /// Whether the relative gap is within `gap_limit` and the residual within `residual_limit`;
    /// the residual, updated with each step, is recomputed before it is trusted.
    pub(super) fn converged(
        &mut self,
        r: &Restriction<M>,
        relative_gap: f64,
        gap_limit: f64,
        residual_limit: f64,
    ) -> bool {
        let within = |r: &SVector<f64, M>| r.amax() <= residual_limit;
        if !(relative_gap <= gap_limit && within(&self.residual)) {
            return false;
        }
        self.residual = residual(r.members, &self.cones, &r.de);
        within(&self.residual)
    }

    /// One predictor-corrector step; the iterate is unchanged if it fails.
    pub(super) fn step(&mut self, r: &Restriction<M>, tol_feas: f64, gap: f64) -> Result<()> {
        let (members, de) = (r.members, &r.de);
        let normal = scale(members, &mut self.cones, &r.null)?;
        let sigma = predict(members, &mut self.cones, &normal, de, gap);
        let (dp, error) = correct(
            members,
            &mut self.cones,
            &normal,
            &self.residual,
            sigma * gap,
            tol_feas,
        );
        let alpha = (STEP_FRACTION * max_step(&self.cones)).min(1.0);
        // Deep in an ill-conditioned end game a direction can overflow; keep the iterate then.
        let finite = |v: &[f64]| v.iter().all(|x| x.is_finite());
        let usable = alpha > 0.0
            && finite(dp.as_slice())
            && self
                .cones
                .iter()
                .all(|c| finite(c.dx.as_slice()) && finite(c.ds.as_slice()));
        if !usable {
            return Err(Error::Solver {
                status: SolverStatus::NumericalError,
            });
        }
        for c in &mut self.cones {
            c.x += c.dx * alpha;
            c.s += c.ds * alpha;
        }
        self.p += dp * alpha;
        self.residual = self.residual * (1.0 - alpha) + error * alpha;
        Ok(())
    }

    /// The current iterate as a restricted solution.
    pub(super) fn restricted(&self) -> Restricted<M> {
        Restricted {
            x: self.cones.iter().map(|c| c.x).collect(),
            dual: self.p,
        }
    }
}

/// `de - A x`.
pub(super) fn residual<const M: usize>(
    members: &[Member<M>],
    cones: &[ConeIterate],
    de: &SVector<f64, M>,
) -> SVector<f64, M> {
    members
        .iter()
        .zip(cones)
        .fold(*de, |r, (m, c)| r - m.block * tail(&c.x))
}

/// `ds = -A^T dp = (0, -block^T dp)`.
pub(super) fn dual_direction<const M: usize>(m: &Member<M>, dp: &SVector<f64, M>) -> Vector4<f64> {
    lift(0.0, &-m.block.tr_mul(dp))
}

/// Computes the scalings and factors the normal matrix `sum block W^2 block^T`.
pub(super) fn scale<const M: usize>(
    members: &[Member<M>],
    cones: &mut [ConeIterate],
    null: &SMatrix<f64, M, M>,
) -> Result<Cholesky<f64, Const<M>>> {
    let mut normal = [0.0; PACKED_MAX];
    for (m, c) in members.iter().zip(cones.iter_mut()) {
        c.det_x = det(&c.x);
        c.det_s = det(&c.s);
        c.w = Scaling::new(&c.x, c.det_x, &c.s, c.det_s)?;
        c.lambda = c.w.apply(&c.s);
        c.w.add_normal_term(m, &mut normal);
    }
    normal_factor(regularize(unpack(&normal), null))
}

/// The affine-scaling (predictor) direction, `lambda o (W ds + W^-1 dx) = -lambda o lambda`: then
/// `W u = -x`, so `M dp = r_p + A x = de`. Leaves it in `dx`, `ds`; returns Mehrotra's centring
/// weight sigma.
pub(super) fn predict<const M: usize>(
    members: &[Member<M>],
    cones: &mut [ConeIterate],
    normal: &Cholesky<f64, Const<M>>,
    de: &SVector<f64, M>,
    gap: f64,
) -> f64 {
    let dp = normal.solve(de);
    let (mut step, mut quadratic) = (f64::INFINITY, 0.0);
    for (m, c) in members.iter().zip(cones.iter_mut()) {
        c.ds = dual_direction(m, &dp);
        c.dx = -c.x - c.w.apply_square(&c.ds);
        step = step.min(c.step());
        quadratic += c.dx.dot(&c.ds);
    }
    // The gap after a step a along it, (x + a dx) . (s + a ds): the linear term
    // x . ds + dx . s is -x . s for this direction.
    let a = step.min(1.0);
    let ratio = ((1.0 - a) + a * a * quadratic / gap).clamp(0.0, 1.0);
    ratio * ratio * ratio
}

/// The combined (corrector) direction,
/// `lambda o (W ds + W^-1 dx) = sigma mu e - lambda o lambda - (W^-1 dx_a) o (W ds_a)`, with the
/// affine direction in `dx`, `ds` on entry and `centring = sigma x . s`. Solves
/// `M dp = r_p - sum block (W u)_v`, `ds = (0, -block^T dp)`, `dx = W u - W^2 ds`, refining dp
/// until `||r_p - A dx||_inf` is a tenth of `max(tol_feas, ||r_p||_inf)`. Returns dp and
/// `r_p - A dx`.
pub(super) fn correct<const M: usize>(
    members: &[Member<M>],
    cones: &mut [ConeIterate],
    normal: &Cholesky<f64, Const<M>>,
    residual: &SVector<f64, M>,
    centring: f64,
    tol_feas: f64,
) -> (SVector<f64, M>, SVector<f64, M>) {
    let mu = centring / cones.len() as f64;
    let mut error = *residual;
    for (m, c) in members.iter().zip(cones.iter_mut()) {
        let w_ds = c.w.apply(&c.ds);
        let winv_dx = -c.lambda - w_ds;
        let mut r = -jordan(&c.lambda, &c.lambda) - jordan(&winv_dx, &w_ds);
        r[0] += mu;
        c.dx = c.w.apply(&jordan_solve(&c.lambda, c.w.det_lambda, &r));
        c.ds = Vector4::zeros();
        error -= m.block * tail(&c.dx);
    }
    let mut dp = SVector::zeros();
    for _ in 0..=REFINEMENTS {
        let delta = normal.solve(&error);
        dp += delta;
        for (m, c) in members.iter().zip(cones.iter_mut()) {
            let dds = dual_direction(m, &delta);
            let ddx = -c.w.apply_square(&dds);
            c.ds += dds;
            c.dx += ddx;
            error -= m.block * tail(&ddx);
        }
        if error.amax() <= 0.1 * tol_feas.max(residual.amax()) {
            break;
        }
    }
    (dp, error)
}

/// Largest step keeping every x_j + a dx_j and s_j + a ds_j in the cone.
pub(super) fn max_step(cones: &[ConeIterate]) -> f64 {
    cones
        .iter()
        .map(ConeIterate::step)
        .fold(f64::INFINITY, f64::min)
}

impl ConeIterate {
    /// Largest step to the cone boundary along (dx, ds).
    pub(super) fn step(&self) -> f64 {
        cone_step(&self.x, &self.dx, self.det_x).min(cone_step(&self.s, &self.ds, self.det_s))
    }
}
