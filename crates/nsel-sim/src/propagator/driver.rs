//! The integration loop shared by every coast: DOP853 steps, the force models' switching
//! functions (the integration stops exactly on each zero and restarts there), an optional
//! terminal event, and the step handler.

use super::handlers::{StepHandler, StepInterpolator};
use super::{Dynamics, State};
use crate::Result;
use crate::events::find_crossing;
use crate::forces::ForceModel;
use crate::integrator::{DenseStep, Dop853, Settings};

/// A terminal event: given a step and the end of the part of it that is being flown, returns the
/// time of the event if it falls in that part, and otherwise moves its own state on to that end.
pub(super) trait Terminal {
    /// `t_end` <= `step.t1()`, `y_end` the state there.
    fn search(&mut self, step: &DenseStep<6>, t_end: f64, y_end: &State) -> Result<Option<f64>>;
}

/// No terminal event: the coast ends at its time limit.
pub(super) struct Never;

impl Terminal for Never {
    fn search(&mut self, _: &DenseStep<6>, _: f64, _: &State) -> Result<Option<f64>> {
        Ok(None)
    }
}

/// How a coast ended.
pub(super) struct End {
    /// Time, s since the coast's reference.
    pub t: f64,
    /// State there.
    pub y: State,
    /// True if the terminal event stopped it (false: the time limit).
    pub terminated: bool,
}

fn switching_values(forces: &[Box<dyn ForceModel>], t_abs: f64, y: &State, out: &mut Vec<f64>) {
    out.clear();
    let r = y.fixed_rows::<3>(0).into_owned();
    for f in forces {
        for k in 0..f.switching_functions() {
            out.push(f.switching_function(k, t_abs, &r));
        }
    }
}

fn switching_value(forces: &[Box<dyn ForceModel>], index: usize, t_abs: f64, y: &State) -> f64 {
    let r = y.fixed_rows::<3>(0).into_owned();
    let mut i = index;
    for f in forces {
        let n = f.switching_functions();
        if i < n {
            return f.switching_function(i, t_abs, &r);
        }
        i -= n;
    }
    f64::NAN
}

/// Hands the part of `step` up to `t_end` (state `y_end`) to the terminal event and the handler;
/// returns the end of the coast if the terminal event falls in it.
fn finish(
    ode: &Dynamics<'_>,
    step: &DenseStep<6>,
    t_end: f64,
    y_end: &State,
    terminal: &mut dyn Terminal,
    handler: &mut dyn StepHandler,
) -> Result<Option<End>> {
    let stop = terminal.search(step, t_end, y_end)?;
    handler.handle_step(&StepInterpolator {
        t_ref: ode.t_ref,
        step,
        t_end: ode.t_ref + stop.unwrap_or(t_end),
    });
    Ok(stop.map(|te| End {
        t: te,
        y: step.interpolate(te),
        terminated: true,
    }))
}

/// Integrates `ode` from (0, `y0`) to at most `t_limit` (> 0, relative to `ode.t_ref`), with the
/// first step `h0` (> 0).
pub(super) fn run(
    ode: &Dynamics<'_>,
    y0: State,
    settings: Settings,
    h0: f64,
    t_limit: f64,
    terminal: &mut dyn Terminal,
    handler: &mut dyn StepHandler,
) -> Result<End> {
    let mut solver = Dop853::with_first_step(ode, 0.0, y0, settings, h0)?;
    let mut g_prev = Vec::new();
    let mut g_end = Vec::new();
    switching_values(ode.forces, ode.t_ref, &y0, &mut g_prev);
    while solver.t() < t_limit {
        let before = solver.clone();
        let step = solver.step(t_limit)?;
        let (t1, y1) = (solver.t(), *solver.y());
        switching_values(ode.forces, ode.t_ref + t1, &y1, &mut g_end);
        // The earliest zero of a switching function inside the step.
        let mut cut: Option<(f64, usize)> = None;
        for (i, (&ga, &gb)) in g_prev.iter().zip(g_end.iter()).enumerate() {
            if ga != 0.0 && gb != 0.0 && (ga > 0.0) != (gb > 0.0) {
                let g = |t: f64, y: &State| switching_value(ode.forces, i, ode.t_ref + t, y);
                let tc = find_crossing(&step, &g, (step.t0, ga), (t1, gb));
                if cut.is_none_or(|(t, _)| tc < t) {
                    cut = Some((tc, i));
                }
            }
        }
        let Some((tc, crossed)) = cut else {
            if let Some(end) = finish(ode, &step, t1, &y1, terminal, handler)? {
                return Ok(end);
            }
            std::mem::swap(&mut g_prev, &mut g_end);
            continue;
        };
        // The step straddles a kink of the acceleration, where neither its error estimate nor its
        // dense output can be trusted: fly it again from its start, ending exactly on the edge.
        // The acceleration is continuous there, so the integration simply goes on.
        solver = before;
        while solver.t() < tc {
            let sub = solver.step(tc)?;
            let (ts, ys) = (solver.t(), *solver.y());
            if let Some(end) = finish(ode, &sub, ts, &ys, terminal, handler)? {
                return Ok(end);
            }
        }
        switching_values(ode.forces, ode.t_ref + tc, solver.y(), &mut g_prev);
        // The crossed function is on its new side from here on.
        g_prev[crossed] = g_end[crossed];
    }
    Ok(End {
        t: solver.t(),
        y: *solver.y(),
        terminated: false,
    })
}
