//! The choice of back end for the impulse SOCP of Eq (92), and the low-level entry point for
//! callers with their own B.

use nalgebra::{DMatrix, SVector};

#[cfg(feature = "clarabel")]
use crate::plan::clarabel_backend::{ClarabelOptions, solve_clarabel};
use crate::plan::problem::{ImpulseProblem, ImpulseSolution};
use crate::plan::structured::{StructuredOptions, solve_structured};
use crate::{Error, Result};

/// Which solver handles the SOCP.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub enum SolverKind {
    /// The structured active-set interior-point solver of [`crate::plan::structured`] (no_std; the
    /// default). It agrees with Clarabel to 1e-8 relative in cost and certifies a gap <= 1e-10.
    #[default]
    Structured,
    /// Clarabel, the general conic solver (feature `clarabel`): the reference.
    #[cfg(feature = "clarabel")]
    Clarabel,
}

impl SolverKind {
    /// The name used in scenario files, the CLI and Python: `"structured"` or `"clarabel"`.
    pub fn as_str(self) -> &'static str {
        match self {
            Self::Structured => "structured",
            #[cfg(feature = "clarabel")]
            Self::Clarabel => "clarabel",
        }
    }
}

impl core::fmt::Display for SolverKind {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        f.write_str(self.as_str())
    }
}

impl core::str::FromStr for SolverKind {
    type Err = crate::Error;
    /// Parses a name of [`SolverKind::as_str`].
    ///
    /// # Errors
    /// [`crate::Error::UnknownName`] for an unknown name (or `"clarabel"` in a build without the
    /// feature).
    fn from_str(name: &str) -> Result<Self> {
        match name {
            "structured" => Ok(Self::Structured),
            #[cfg(feature = "clarabel")]
            "clarabel" => Ok(Self::Clarabel),
            _ => Err(crate::Error::UnknownName {
                what: "solver",
                expected: "\"structured\" or \"clarabel\"",
            }),
        }
    }
}

/// The back end and its tolerances.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct SolverOptions {
    /// Which solver.
    pub kind: SolverKind,
    /// Settings of the structured solver.
    pub structured: StructuredOptions,
    /// Settings of Clarabel.
    #[cfg(feature = "clarabel")]
    pub clarabel: ClarabelOptions,
}

impl SolverOptions {
    /// Default tolerances for the given solver.
    pub fn new(kind: SolverKind) -> Self {
        Self {
            kind,
            ..Self::default()
        }
    }
}

/// Solves an equilibrated problem with the chosen back end. `warm_start` is the `dual` of a
/// previous, similar solution; the structured solver uses it to seed its working set, Clarabel
/// ignores it.
///
/// # Errors
/// [`crate::Error::Infeasible`] when de is out of reach; [`crate::Error::Solver`] on any other
/// failure of the solver.
pub fn solve<const M: usize>(
    problem: &ImpulseProblem<M>,
    options: &SolverOptions,
    warm_start: Option<&[f64]>,
) -> Result<ImpulseSolution> {
    match options.kind {
        SolverKind::Structured => solve_structured(problem, &options.structured, warm_start),
        #[cfg(feature = "clarabel")]
        SolverKind::Clarabel => solve_clarabel(problem, &options.clarabel),
    }
}

/// `min sum_j ||dv_j||  s.t.  B dv = de` (Eq 92) for your own B (m x 3N, columns per burn in the
/// local radial / in-track / cross-track frame, m/s) and de (m values: a \[m\], xi, eta, zeta, psi
/// for the five rows of Eq 90, then the mean longitude for a sixth).
///
/// The row count m (1 to [`crate::plan::MAX_ROWS`]) is read from B at run time and picks the
/// matching [`ImpulseProblem<M>`]; the solution's `dual` has m entries.
///
/// # Errors
/// [`crate::Error::Dimension`] (B with 0 or more than [`crate::plan::MAX_ROWS`] rows, or de of a
/// length other than B's rows) or [`crate::Error::NonFinite`] for bad input, then as [`solve`].
///
/// # Examples
/// ```
/// use nsel_core::plan::{SolverKind, control_matrix, solve_impulses};
/// use nsel_core::{ClassicalElements, MU_EARTH};
/// let n = ClassicalElements::new(42_164e3, 0.01, 0.1, 0.0, 0.0, 0.0)?.to_nonsingular()?;
/// let b = control_matrix(&n, 30f64.to_radians(), MU_EARTH)?;
/// let de = [100.0, 1e-4, -2e-4, 1e-5, 0.0];
/// let sol = solve_impulses(&b, &de, SolverKind::Structured)?;
/// assert!(sol.cost >= sol.lower_bound && sol.relative_gap() < 1e-9);
/// # Ok::<(), nsel_core::Error>(())
/// ```
pub fn solve_impulses(b: &DMatrix<f64>, de: &[f64], solver: SolverKind) -> Result<ImpulseSolution> {
    /// Solves with M rows; de has M entries (checked by the caller).
    fn rows<const M: usize>(
        b: &DMatrix<f64>,
        de: &[f64],
        solver: SolverKind,
    ) -> Result<ImpulseSolution> {
        let de = SVector::<f64, M>::from_column_slice(de);
        solve(
            &ImpulseProblem::new(b, &de)?,
            &SolverOptions::new(solver),
            None,
        )
    }
    by_rows(b, de, |m| match m {
        1 => rows::<1>(b, de, solver),
        2 => rows::<2>(b, de, solver),
        3 => rows::<3>(b, de, solver),
        4 => rows::<4>(b, de, solver),
        5 => rows::<5>(b, de, solver),
        _ => rows::<6>(b, de, solver),
    })
}

/// Checks that de has one entry per row of B and that B has 1 to [`crate::plan::MAX_ROWS`] rows,
/// then calls `f` with the row count (the caller picks its `M` from it).
///
/// # Errors
/// [`crate::Error::Dimension`] for a mismatch or a row count out of range; then `f`'s.
pub(crate) fn by_rows<T>(
    b: &DMatrix<f64>,
    de: &[f64],
    f: impl FnOnce(usize) -> Result<T>,
) -> Result<T> {
    if de.len() != b.nrows() {
        return Err(Error::Dimension {
            what: "entries of de (one per row of B)",
            expected: b.nrows(),
            got: de.len(),
        });
    }
    match b.nrows() {
        got @ 1..=crate::plan::MAX_ROWS => f(got),
        got => Err(Error::Dimension {
            what: "rows of B (1 to MAX_ROWS)",
            expected: if got == 0 { 1 } else { crate::plan::MAX_ROWS },
            got,
        }),
    }
}
