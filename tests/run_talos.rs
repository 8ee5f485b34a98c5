//! End to end: the paper's task. Talos, in static balance, turns the box upside down on the
//! table from a seeded noisy start (encoder noise, marker noise on the box and on the
//! estimated table): the run succeeds with the box within 1 cm and 2° of its flipped goal,
//! and its path goes through a state where both hands hold the box (the regrasp that the
//! flip needs: no single grasp can turn it over and put it down).

mod run_common;

use run_common::*;

#[test]
fn talos_flips_the_box_from_a_noisy_start() {
    let report = run("talos-box-flip", &[], 0, None);
    println!("{}", report.summary());
    assert_success(&report);
    let both_hands = report.visited_states.iter().any(|s| {
        s.contains("talos/left_gripper grasps") && s.contains("talos/right_gripper grasps")
    });
    assert!(both_hands, "no regrasp: {:?}", report.visited_states);
}
