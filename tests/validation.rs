//! Sec II.D: the linear map against exact relative motion for Table 1's chief and deputy.
mod common;

use common::MU;
use nsel::validation::{linear_map_accuracy, table1_chief, table1_deputy};

#[test]
fn table1_linear_map_within_second_order_floor_and_hcw_far_worse() {
    let report = linear_map_accuracy(&table1_chief(), &table1_deputy(), 5.0, 2000, MU).unwrap();
    let lin = report.linear_map_max;
    let hcw = report.hcw_max;
    println!(
        "linear map: {:.4e} m, {:.4e} m/s; hcw: {:.4e} m, {:.4e} m/s",
        lin.position_m, lin.velocity_m_s, hcw.position_m, hcw.velocity_m_s
    );
    // Second-order floor rho^2 / (2 r) with rho the largest separation over the span (ERRATA 3).
    let rho = report
        .samples
        .iter()
        .map(|s| s.separation_m)
        .fold(0.0, f64::max);
    assert!((1.0e3..1.3e3).contains(&rho), "separation {rho}");
    let floor = rho * rho / (2.0 * 42_164.0e3 * (1.0 - 1e-4));
    assert!(
        lin.position_m <= 2.0 * floor,
        "{} > {}",
        lin.position_m,
        2.0 * floor
    );
    assert!(
        lin.position_m > 1e-4,
        "implausibly small: {}",
        lin.position_m
    );
    assert!(lin.velocity_m_s < 1e-5);
    assert!(hcw.position_m >= 100.0 * lin.position_m);
}
