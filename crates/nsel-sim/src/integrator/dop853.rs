//! The DOP853 stepper (Hairer, Norsett & Wanner 1993, Sec II.10; the step-size control and the
//! initial step of their code DOP853).

use nalgebra::SVector;

use super::tableau::{A, A_DENSE, B, BHH, C, C_DENSE, D, ER};
use super::{DenseStep, Ode, Settings};
use crate::{Error, Result};

/// Safety factor and step-ratio bounds of DOP853 (`SAFE`, `FAC1`, `FAC2`).
const SAFE: f64 = 0.9;
const FAC_MIN: f64 = 0.333;
const FAC_MAX: f64 = 6.0;

/// An integration in progress: the current time, state, derivative and step size. Cloning it
/// saves the integration to take a step again (the ODE is borrowed, not cloned).
#[derive(Debug)]
pub struct Dop853<'a, O, const N: usize> {
    ode: &'a O,
    settings: Settings,
    t: f64,
    y: SVector<f64, N>,
    f: SVector<f64, N>,
    h: f64,
    facold: f64,
    steps: usize,
}

impl<O, const N: usize> Clone for Dop853<'_, O, N> {
    fn clone(&self) -> Self {
        Self { ..*self }
    }
}

impl<'a, O: Ode<N>, const N: usize> Dop853<'a, O, N> {
    /// Starts an integration of `ode` from (`t0`, `y0`), forward in time.
    ///
    /// # Errors
    /// Invalid settings, or a non-finite initial state.
    pub fn new(ode: &'a O, t0: f64, y0: SVector<f64, N>, settings: Settings) -> Result<Self> {
        Self::start(ode, t0, y0, settings, None)
    }

    /// Starts an integration of `ode` from (`t0`, `y0`) with the first step `h0` (> 0, capped at
    /// `h_max`) instead of Hairer's estimate: for a caller that knows the time scale of its
    /// problem. The step control takes over from the first step (a step too large is rejected and
    /// shrunk like any other).
    ///
    /// # Errors
    /// As [`Dop853::new`], and [`Error::InvalidParameter`] unless `h0` is positive and finite.
    pub fn with_first_step(
        ode: &'a O,
        t0: f64,
        y0: SVector<f64, N>,
        settings: Settings,
        h0: f64,
    ) -> Result<Self> {
        if !(h0 > 0.0 && h0.is_finite()) {
            return Err(Error::InvalidParameter {
                name: "h0",
                value: h0,
                reason: "must be positive and finite",
            });
        }
        Self::start(ode, t0, y0, settings, Some(h0))
    }

    fn start(
        ode: &'a O,
        t0: f64,
        y0: SVector<f64, N>,
        settings: Settings,
        h0: Option<f64>,
    ) -> Result<Self> {
        settings.validate()?;
        if !y0.iter().all(|x| x.is_finite()) {
            return Err(Error::NonFinite { t_s: t0 });
        }
        let f = ode.derivative(t0, &y0);
        let mut s = Self {
            ode,
            settings,
            t: t0,
            y: y0,
            f,
            h: 0.0,
            facold: 1e-4,
            steps: 0,
        };
        s.h = h0.map_or_else(|| s.initial_step(), |h| h.min(settings.h_max));
        Ok(s)
    }

    /// The current time.
    pub fn t(&self) -> f64 {
        self.t
    }

    /// The current state.
    pub fn y(&self) -> &SVector<f64, N> {
        &self.y
    }

    /// Accepted and rejected steps so far.
    pub fn steps(&self) -> usize {
        self.steps
    }

    fn scale(&self, a: &SVector<f64, N>, b: &SVector<f64, N>) -> SVector<f64, N> {
        a.zip_map(b, |x, y| {
            self.settings.atol + self.settings.rtol * x.abs().max(y.abs())
        })
    }

    /// Hairer's `HINIT` for an 8th-order method.
    fn initial_step(&self) -> f64 {
        let sk = self.scale(&self.y, &self.y);
        let dnf = self.f.component_div(&sk).norm_squared() / N as f64;
        let dny = self.y.component_div(&sk).norm_squared() / N as f64;
        let mut h = if dnf <= 1e-10 || dny <= 1e-10 {
            1e-6
        } else {
            (dny / dnf).sqrt() * 0.01
        };
        h = h.min(self.settings.h_max);
        let y1 = self.y + self.f * h;
        let f1 = self.ode.derivative(self.t + h, &y1);
        let der2 = ((f1 - self.f).component_div(&sk).norm_squared() / N as f64).sqrt() / h;
        let der12 = der2.max(dnf.sqrt());
        let h1 = if der12 <= 1e-15 {
            (h * 1e-3).max(1e-6)
        } else {
            (0.01 / der12).powf(1.0 / 8.0)
        };
        (100.0 * h).min(h1).min(self.settings.h_max)
    }

    /// Takes one accepted step that does not pass `t_limit` (> t) and returns its dense output.
    ///
    /// # Errors
    /// [`Error::TooManySteps`], [`Error::StepTooSmall`] or [`Error::NonFinite`].
    pub fn step(&mut self, t_limit: f64) -> Result<DenseStep<N>> {
        let mut rejected = false;
        loop {
            self.steps += 1;
            if self.steps > self.settings.max_steps {
                return Err(Error::TooManySteps {
                    max_steps: self.settings.max_steps,
                });
            }
            let mut h = self.h.min(t_limit - self.t);
            if h <= 1e-14 * self.t.abs().max(1.0) {
                // The limit is within rounding of the current time: a zero-length step.
                h = t_limit - self.t;
            }
            if h.is_nan() || h <= 0.0 {
                return Err(Error::StepTooSmall {
                    t_s: self.t,
                    h_s: h,
                });
            }
            let mut k = [SVector::<f64, N>::zeros(); 16];
            k[0] = self.f;
            for i in 1..12 {
                let mut inc = SVector::<f64, N>::zeros();
                for (j, kj) in k.iter().enumerate().take(i) {
                    if A[i][j] != 0.0 {
                        inc += kj * A[i][j];
                    }
                }
                k[i] = self.ode.derivative(self.t + C[i] * h, &(self.y + inc * h));
            }
            let mut incr = SVector::<f64, N>::zeros();
            let mut e5 = SVector::<f64, N>::zeros();
            for j in 0..12 {
                if B[j] != 0.0 {
                    incr += k[j] * B[j];
                }
                if ER[j] != 0.0 {
                    e5 += k[j] * ER[j];
                }
            }
            let y_new = self.y + incr * h;
            if !y_new.iter().all(|x| x.is_finite()) {
                return Err(Error::NonFinite { t_s: self.t + h });
            }
            let e3 = incr - k[0] * BHH[0] - k[8] * BHH[1] - k[11] * BHH[2];
            let sk = self.scale(&self.y, &y_new);
            let err5 = e5.component_div(&sk).norm_squared();
            let err3 = e3.component_div(&sk).norm_squared();
            let mut deno = err5 + 0.01 * err3;
            if deno <= 0.0 {
                deno = 1.0;
            }
            let err = h * err5 * (1.0 / (N as f64 * deno)).sqrt();
            let fac11 = err.powf(0.125);
            if err <= 1.0 {
                self.facold = err.max(1e-4);
                let fac = (fac11 / SAFE).clamp(1.0 / FAC_MAX, 1.0 / FAC_MIN);
                let mut h_new = (h / fac).min(self.settings.h_max);
                if rejected {
                    h_new = h_new.min(h);
                }
                k[12] = self.ode.derivative(self.t + h, &y_new);
                let dense = self.dense(&mut k, &y_new, h);
                self.t += h;
                self.y = y_new;
                self.f = k[12];
                self.h = h_new;
                return Ok(dense);
            }
            rejected = true;
            self.h = h / (fac11 / SAFE).min(1.0 / FAC_MIN);
            if self.h < 1e-12 * self.t.abs().max(1.0) {
                return Err(Error::StepTooSmall {
                    t_s: self.t,
                    h_s: self.h,
                });
            }
        }
    }

    /// The dense-output coefficients of an accepted step (DOP853's `rcont1`..`rcont8`).
    fn dense(
        &self,
        k: &mut [SVector<f64, N>; 16],
        y_new: &SVector<f64, N>,
        h: f64,
    ) -> DenseStep<N> {
        for (e, (&c, a)) in C_DENSE.iter().zip(A_DENSE.iter()).enumerate() {
            let i = 13 + e;
            let mut inc = SVector::<f64, N>::zeros();
            for (j, kj) in k.iter().enumerate().take(i) {
                if a[j] != 0.0 {
                    inc += kj * a[j];
                }
            }
            k[i] = self.ode.derivative(self.t + c * h, &(self.y + inc * h));
        }
        let ydiff = y_new - self.y;
        let bspl = k[0] * h - ydiff;
        let mut r = [SVector::<f64, N>::zeros(); 8];
        r[0] = self.y;
        r[1] = ydiff;
        r[2] = bspl;
        r[3] = ydiff - k[12] * h - bspl;
        for (row, d) in D.iter().enumerate() {
            let mut acc = SVector::<f64, N>::zeros();
            for (j, kj) in k.iter().enumerate() {
                if d[j] != 0.0 {
                    acc += kj * d[j];
                }
            }
            r[4 + row] = acc * h;
        }
        DenseStep {
            t0: self.t,
            h,
            coefficients: r,
        }
    }
}
