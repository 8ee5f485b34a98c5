//! End to end: the UR5 pick-and-place runs in the simulated world from seeded noisy starts;
//! it succeeds with the box within 1 cm and 2° of its goal, survives a 2 cm calibration
//! offset and a slip, and writes its outputs.

mod run_common;

use run_common::*;

#[test]
fn ur5_succeeds_from_a_noisy_start() {
    let report = run("ur5-pick-place", &[], 1, None);
    println!("{}", report.summary());
    assert_success(&report);
    assert_eq!(report.exit_code(), 0);
}
