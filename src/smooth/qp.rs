//! A small dense convex QP, solved with clarabel:
//!
//! ```text
//! minimise ½ xᵀ P x + qᵀ x   subject to   E x = e,   G x ≤ h,   ‖C_k x + c_k‖₂ ≤ r_k
//! ```
//!
//! posed to clarabel as `A x + s = b` with `A = [E; G; 0; −C_1; …]`,
//! `b = [e; h; r_1; c_1; …]` and cones `[ZeroConeT(rows of E),
//! NonnegativeConeT(rows of G), SecondOrderConeT(1 + rows of C_k)…]`, `P`
//! given by its upper triangle. Convergence is data ([`QpStatus`]); only malformed
//! input is an error.

use clarabel::algebra::CscMatrix;
use clarabel::solver::{
    DefaultSettingsBuilder, DefaultSolver, IPSolver, SolverStatus, SupportedConeT,
};
use serde::{Deserialize, Serialize};

/// A dense QP.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct DenseQp {
    /// Symmetric positive semidefinite `P`, n×n (rows).
    pub p: Vec<Vec<f64>>,
    /// Linear term `q`, n.
    pub q: Vec<f64>,
    /// Equality rows `E`, each n long.
    pub eq_rows: Vec<Vec<f64>>,
    /// Equality right-hand sides `e`.
    pub eq_rhs: Vec<f64>,
    /// Inequality rows `G` (`G x ≤ h`), each n long.
    pub le_rows: Vec<Vec<f64>>,
    /// Inequality right-hand sides `h`.
    pub le_rhs: Vec<f64>,
    /// Norm bounds `‖C x + c‖₂ ≤ r` (second-order cones).
    pub norm_le: Vec<NormBound>,
}

/// A norm bound `‖C x + c‖₂ ≤ r` (a second-order cone constraint).
#[derive(Debug, Clone, PartialEq, Default)]
pub struct NormBound {
    /// Rows of `C`, each n long.
    pub rows: Vec<Vec<f64>>,
    /// Offset `c`, one per row.
    pub offset: Vec<f64>,
    /// Bound `r` (≥ 0).
    pub bound: f64,
}

/// How a QP solve ended.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum QpStatus {
    /// Solved to full accuracy.
    Solved,
    /// Solved to reduced accuracy.
    AlmostSolved,
    /// The constraints cannot all hold.
    Infeasible,
    /// The objective is unbounded below.
    Unbounded,
    /// The solver stopped without a solution (iterations, numerics).
    Failed,
}

impl QpStatus {
    /// What the status means, in a user's words.
    pub fn describe(&self) -> &'static str {
        match self {
            QpStatus::Solved => "step found",
            QpStatus::AlmostSolved => "step found (to reduced accuracy)",
            QpStatus::Infeasible => "no step meets every limit",
            QpStatus::Unbounded => "the step problem is unbounded",
            QpStatus::Failed => "the QP solver gave up",
        }
    }

    /// Whether `x` is a usable solution.
    pub fn is_solved(&self) -> bool {
        matches!(self, QpStatus::Solved | QpStatus::AlmostSolved)
    }
}

/// Result of a solve.
#[derive(Debug, Clone, PartialEq)]
pub struct QpOutcome {
    /// How the solver ended (solved, almost solved, infeasible, unbounded, failed).
    pub status: QpStatus,
    /// Minimiser (meaningful when solved).
    pub x: Vec<f64>,
    /// `½ xᵀPx + qᵀx` at `x`.
    pub objective: f64,
}

/// Malformed QP input.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum QpError {
    /// Inconsistent dimensions.
    #[error("QP dimensions: {0}")]
    Dimensions(String),
    /// A NaN or infinite coefficient.
    #[error("QP data: {0} has a non-finite entry")]
    NonFinite(&'static str),
    /// Clarabel rejected the problem.
    #[error("QP setup: {0}")]
    Setup(String),
}

/// Solves `qp` with clarabel.
pub fn solve_qp(qp: &DenseQp) -> Result<QpOutcome, QpError> {
    let n = qp.q.len();
    if qp.p.len() != n || qp.p.iter().any(|r| r.len() != n) {
        return Err(QpError::Dimensions(format!("P must be {n}×{n}")));
    }
    if qp.eq_rows.len() != qp.eq_rhs.len() || qp.le_rows.len() != qp.le_rhs.len() {
        return Err(QpError::Dimensions(
            "one right-hand side per constraint row".into(),
        ));
    }
    if qp
        .norm_le
        .iter()
        .any(|c| c.rows.len() != c.offset.len() || c.rows.is_empty())
    {
        return Err(QpError::Dimensions(
            "a norm bound needs one offset per row and at least one row".into(),
        ));
    }
    let cone_rows = qp.norm_le.iter().flat_map(|c| &c.rows);
    if qp
        .eq_rows
        .iter()
        .chain(&qp.le_rows)
        .chain(cone_rows)
        .any(|r| r.len() != n)
    {
        return Err(QpError::Dimensions(format!(
            "constraint rows must have {n} entries"
        )));
    }
    let fin = |v: &[f64]| v.iter().all(|x| x.is_finite());
    if !qp.p.iter().all(|r| fin(r)) {
        return Err(QpError::NonFinite("P"));
    }
    if !fin(&qp.q) {
        return Err(QpError::NonFinite("q"));
    }
    if !qp.eq_rows.iter().chain(&qp.le_rows).all(|r| fin(r)) || !fin(&qp.eq_rhs) || !fin(&qp.le_rhs)
    {
        return Err(QpError::NonFinite("constraints"));
    }
    if !qp
        .norm_le
        .iter()
        .all(|c| c.rows.iter().all(|r| fin(r)) && fin(&c.offset) && c.bound.is_finite())
    {
        return Err(QpError::NonFinite("norm bounds"));
    }
    let (mut pi, mut pj, mut pv) = (Vec::new(), Vec::new(), Vec::new());
    for i in 0..n {
        for j in i..n {
            let v = 0.5 * (qp.p[i][j] + qp.p[j][i]);
            if v != 0.0 {
                pi.push(i);
                pj.push(j);
                pv.push(v);
            }
        }
    }
    let p = CscMatrix::new_from_triplets(n, n, pi, pj, pv);
    // Rows of A with b: E x + s = e, G x + s = h, and per norm bound
    // s = (r, C x + c), i.e. the rows (0, −C) with (r, c).
    let zero = vec![0.0; n];
    let mut rows: Vec<(Vec<f64>, f64)> = qp
        .eq_rows
        .iter()
        .zip(&qp.eq_rhs)
        .chain(qp.le_rows.iter().zip(&qp.le_rhs))
        .map(|(r, &b)| (r.clone(), b))
        .collect();
    for c in &qp.norm_le {
        rows.push((zero.clone(), c.bound));
        for (r, &o) in c.rows.iter().zip(&c.offset) {
            rows.push((r.iter().map(|v| -v).collect(), o));
        }
    }
    let m = rows.len();
    let (mut ai, mut aj, mut av) = (Vec::new(), Vec::new(), Vec::new());
    for (r, (row, _)) in rows.iter().enumerate() {
        for (j, &v) in row.iter().enumerate() {
            if v != 0.0 {
                ai.push(r);
                aj.push(j);
                av.push(v);
            }
        }
    }
    let a = CscMatrix::new_from_triplets(m, n, ai, aj, av);
    let b: Vec<f64> = rows.iter().map(|r| r.1).collect();
    let mut cones = Vec::new();
    if !qp.eq_rows.is_empty() {
        cones.push(SupportedConeT::ZeroConeT(qp.eq_rows.len()));
    }
    if !qp.le_rows.is_empty() {
        cones.push(SupportedConeT::NonnegativeConeT(qp.le_rows.len()));
    }
    for c in &qp.norm_le {
        cones.push(SupportedConeT::SecondOrderConeT(1 + c.rows.len()));
    }
    let settings = DefaultSettingsBuilder::default()
        .verbose(false)
        .max_iter(200)
        .build()
        .map_err(|e| QpError::Setup(format!("{e:?}")))?;
    let mut solver = DefaultSolver::new(&p, &qp.q, &a, &b, &cones, settings)
        .map_err(|e| QpError::Setup(e.to_string()))?;
    solver.solve();
    let status = match solver.solution.status {
        SolverStatus::Solved => QpStatus::Solved,
        SolverStatus::AlmostSolved => QpStatus::AlmostSolved,
        SolverStatus::PrimalInfeasible | SolverStatus::AlmostPrimalInfeasible => {
            QpStatus::Infeasible
        }
        SolverStatus::DualInfeasible | SolverStatus::AlmostDualInfeasible => QpStatus::Unbounded,
        _ => QpStatus::Failed,
    };
    let x = solver.solution.x.clone();
    let objective = 0.5
        * (0..n)
            .map(|i| x[i] * (0..n).map(|j| qp.p[i][j] * x[j]).sum::<f64>())
            .sum::<f64>()
        + qp.q.iter().zip(&x).map(|(a, b)| a * b).sum::<f64>();
    Ok(QpOutcome {
        status,
        x,
        objective,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn box_constrained_projection_has_the_analytic_solution() {
        // min ‖x − c‖² s.t. x ≤ u  ⇒  x = min(c, u); objective ½xᵀ(2I)x − 2cᵀx.
        let c = [1.0, -2.0, 3.0];
        let u = [0.5, 0.0, 4.0];
        let qp = DenseQp {
            p: (0..3)
                .map(|i| (0..3).map(|j| if i == j { 2.0 } else { 0.0 }).collect())
                .collect(),
            q: c.iter().map(|v| -2.0 * v).collect(),
            le_rows: (0..3)
                .map(|i| (0..3).map(|j| if i == j { 1.0 } else { 0.0 }).collect())
                .collect(),
            le_rhs: u.to_vec(),
            ..Default::default()
        };
        let out = solve_qp(&qp).unwrap();
        assert_eq!(out.status, QpStatus::Solved);
        for i in 0..3 {
            assert!((out.x[i] - c[i].min(u[i])).abs() < 1e-7, "{:?}", out.x);
        }
    }

    #[test]
    fn equality_constrained_minimum_norm() {
        // min ½‖x‖² s.t. x1 + x2 = 1  ⇒  x = (½, ½), objective ¼.
        let qp = DenseQp {
            p: vec![vec![1.0, 0.0], vec![0.0, 1.0]],
            q: vec![0.0, 0.0],
            eq_rows: vec![vec![1.0, 1.0]],
            eq_rhs: vec![1.0],
            ..Default::default()
        };
        let out = solve_qp(&qp).unwrap();
        assert!(out.status.is_solved());
        assert!((out.x[0] - 0.5).abs() < 1e-7 && (out.x[1] - 0.5).abs() < 1e-7);
        assert!((out.objective - 0.25).abs() < 1e-7);
    }

    #[test]
    fn norm_bound_projects_onto_the_disc() {
        // min ‖x − (3, 4)‖² s.t. ‖x − (1, 0)‖ ≤ 1  ⇒  x = (1, 0) + (2, 4)/√20, by hand.
        let qp = DenseQp {
            p: vec![vec![2.0, 0.0], vec![0.0, 2.0]],
            q: vec![-6.0, -8.0],
            norm_le: vec![NormBound {
                rows: vec![vec![1.0, 0.0], vec![0.0, 1.0]],
                offset: vec![-1.0, 0.0],
                bound: 1.0,
            }],
            ..Default::default()
        };
        let out = solve_qp(&qp).unwrap();
        assert!(out.status.is_solved());
        let k = 20f64.sqrt();
        assert!((out.x[0] - (1.0 + 2.0 / k)).abs() < 1e-6, "{:?}", out.x);
        assert!((out.x[1] - 4.0 / k).abs() < 1e-6, "{:?}", out.x);
        let bad = DenseQp {
            norm_le: vec![NormBound {
                rows: vec![vec![1.0, 0.0]],
                offset: vec![],
                bound: 1.0,
            }],
            ..qp
        };
        assert!(matches!(solve_qp(&bad), Err(QpError::Dimensions(_))));
    }

    #[test]
    fn infeasible_is_a_status_and_bad_input_an_error() {
        let qp = DenseQp {
            p: vec![vec![1.0]],
            q: vec![0.0],
            le_rows: vec![vec![1.0], vec![-1.0]],
            le_rhs: vec![-1.0, -1.0], // x ≤ −1 and x ≥ 1
            ..Default::default()
        };
        assert_eq!(solve_qp(&qp).unwrap().status, QpStatus::Infeasible);
        let bad = DenseQp {
            p: vec![vec![f64::NAN]],
            q: vec![0.0],
            ..Default::default()
        };
        assert!(matches!(solve_qp(&bad), Err(QpError::NonFinite("P"))));
        let bad = DenseQp {
            p: vec![vec![1.0, 0.0]],
            q: vec![0.0],
            ..Default::default()
        };
        assert!(matches!(solve_qp(&bad), Err(QpError::Dimensions(_))));
    }
}
