//! End to end: the paper's task. Talos, in static balance, turns the box upside down on the
//! table from a seeded noisy start (encoder noise, marker noise on the box and on the
//! estimated table), every segment executed by its transition's compiled stack of tasks
//! (balance ≻ held grasps ≻ the step's task ≻ posture): the run succeeds with the box within
//! 1 cm and 2° of its flipped goal, through a state where both hands hold the box (the
//! regrasp the flip needs); at every tick the feet stay within 1 mm of where they stood, the
//! centre of mass inside their support polygon, and a held box within 1 mm of where it was
//! grasped in the hand.

mod run_common;

use run_common::*;

#[test]
fn talos_flips_the_box_in_balance_with_the_compiled_stacks() {
    let (artifact, model) = example("talos-box-flip");
    let mut watch = HeldObjectWatch::new(&artifact, model.clone());
    let report = run_with(&artifact, model, &[], 0, &mut watch);
    println!("{}", report.summary());
    assert_success(&report);
    let both_hands = report.visited_states.iter().any(|s| {
        s.contains("talos/left_gripper grasps") && s.contains("talos/right_gripper grasps")
    });
    assert!(both_hands, "no regrasp: {:?}", report.visited_states);
    assert_executed_by_the_compiled_stacks(&artifact, &report);
    let stats = &report.execution.statistics;
    let drift = stats.max_foot_drift_m.expect("Talos balances");
    assert!(drift < 1e-3, "a foot drifted {drift} m");
    let margin = stats.min_com_margin_m.expect("Talos balances");
    assert!(
        margin >= 0.0,
        "the centre of mass left the support polygon by {margin} m"
    );
    assert_eq!(stats.max_joint_limit_violation, 0.0);
    assert!(watch.held_ticks > 1000, "{} ticks held", watch.held_ticks);
    assert!(
        watch.max_slip_m < 1e-3,
        "the held box moved {} m in the hand",
        watch.max_slip_m
    );
}
