//! Shared fixture of the end-to-end run tests: compile an example, build its model, run it
//! in the simulated world with the supervisor.

#![allow(dead_code)]

use std::path::Path;
use std::sync::Arc;

use agimus_compiler::emit::to_artifact;
use agimus_compiler::spec::{load, LoadOptions};
use agimus_compiler::{compile, CompileOptions};
use agimus_runtime::artifact::Artifact;
use agimus_runtime::exec::system::{run_artifact, RunOptions};
use agimus_runtime::exec::{ExecObserver, FaultSet, NoObserver, RunReport};
use agimus_runtime::model::{Model, PackageResolver};

/// Compiles `examples/<name>/task.yaml` and builds its model.
pub fn example(name: &str) -> (Artifact, Arc<Model>) {
    let path = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("examples")
        .join(name)
        .join("task.yaml");
    let (task, _warnings) = match load(&path, &LoadOptions::default()) {
        Ok(t) => t,
        Err(errors) => panic!("{name}: {errors:?}"),
    };
    let compiled = compile(&task, &CompileOptions::default()).expect("compiles");
    let artifact = to_artifact(&compiled).expect("emits");
    let model =
        agimus_runtime::artifact::build_model(&artifact, &PackageResolver::new()).expect("model");
    (artifact, Arc::new(model))
}

/// Runs an example with `faults`, seeded, with an optional observer.
pub fn run(
    name: &str,
    faults: &[&str],
    seed: u64,
    observer: Option<&mut dyn ExecObserver>,
) -> RunReport {
    let (artifact, model) = example(name);
    let mut none = NoObserver;
    let observer = match observer {
        Some(o) => o,
        None => &mut none,
    };
    run_with(&artifact, model, faults, seed, observer)
}

/// Asserts success and the final pose within 1 cm and 2°.
pub fn assert_success(report: &RunReport) {
    assert!(
        report.success,
        "{}\n{:#?}",
        report.summary(),
        report.failures
    );
    for e in &report.final_errors {
        assert!(e.position_m < 0.01 && e.rotation_deg < 2.0, "{e:?}");
    }
}

/// Watches, on the true configuration, how far a held object moves relative to the true
/// frame of the gripper holding it (from the grasp event on; the worlds here have no
/// calibration fault, so the true gripper frame is the model's).
pub struct HeldObjectWatch {
    model: Arc<Model>,
    data: agimus_runtime::model::Data,
    artifact: Artifact,
    held: Option<(
        agimus_runtime::model::FrameId,
        usize,
        Option<agimus_runtime::math::Se3>,
    )>,
    /// The largest displacement of the held object in its gripper's frame (m).
    pub max_slip_m: f64,
    /// Ticks watched while an object was held.
    pub held_ticks: usize,
}

impl HeldObjectWatch {
    /// A watch over the runs of `artifact` on `model`.
    pub fn new(artifact: &Artifact, model: Arc<Model>) -> Self {
        HeldObjectWatch {
            data: agimus_runtime::model::Data::new(&model),
            model,
            artifact: artifact.clone(),
            held: None,
            max_slip_m: 0.0,
            held_ticks: 0,
        }
    }
}

impl ExecObserver for HeldObjectWatch {
    fn on_world_event(&mut self, event: &agimus_runtime::exec::WorldEvent) {
        use agimus_runtime::exec::WorldEventKind;
        match &event.kind {
            WorldEventKind::Grasped {
                gripper, handle, ..
            } if self.held.is_none() => {
                let frame = self.model.frame_id(gripper).expect("gripper frame");
                let object = self
                    .artifact
                    .handles
                    .iter()
                    .find(|h| &h.name == handle)
                    .map(|h| h.object.clone())
                    .expect("handle");
                let oi = self
                    .artifact
                    .objects
                    .iter()
                    .position(|o| o.name == object)
                    .expect("object");
                self.held = Some((frame, oi, None));
            }
            WorldEventKind::Released { .. } | WorldEventKind::Slipped { .. } => self.held = None,
            _ => {}
        }
    }

    fn on_tick(&mut self, tick: &agimus_runtime::exec::TickRecord<'_>) {
        let Some((frame, oi, start)) = &mut self.held else {
            return;
        };
        agimus_runtime::model::forward_kinematics(&self.model, &mut self.data, tick.q);
        let x_wg = agimus_runtime::model::frame_placement(&self.model, &mut self.data, *frame);
        let x_go = x_wg.inverse_mul(&tick.objects[*oi]);
        let start = *start.get_or_insert(x_go);
        self.max_slip_m = self
            .max_slip_m
            .max((x_go.translation - start.translation).norm());
        self.held_ticks += 1;
    }
}

/// Runs `artifact` on `model` with `faults`, seeded, under `observer`.
pub fn run_with(
    artifact: &Artifact,
    model: Arc<Model>,
    faults: &[&str],
    seed: u64,
    observer: &mut dyn ExecObserver,
) -> RunReport {
    let options = RunOptions {
        seed,
        faults: FaultSet::parse(faults).unwrap(),
        start_offset_m: 0.01,
        start_yaw_rad: 0.1,
        ..RunOptions::default()
    };
    run_artifact(artifact, model, &options, observer).expect("run set-up")
}

/// Asserts that every segment was executed by its compiled stack of tasks: the executor's
/// name, one summary per executed segment, each with its controller's tasks and a finite
/// error for every one of them.
pub fn assert_executed_by_the_compiled_stacks(artifact: &Artifact, report: &RunReport) {
    assert_eq!(report.execution.executor, "stack of tasks");
    assert_eq!(report.execution.segments.len(), report.segments_executed);
    for s in &report.execution.segments {
        let def = artifact
            .controllers
            .iter()
            .find(|c| c.name == s.transition)
            .unwrap_or_else(|| panic!("no controller for `{}`", s.transition));
        let names: Vec<&str> = def
            .levels
            .iter()
            .flatten()
            .map(|t| t.name.as_str())
            .collect();
        let executed: Vec<&str> = s.tasks.iter().map(|t| t.task.as_str()).collect();
        assert_eq!(executed, names, "segment {} (`{}`)", s.index, s.transition);
        for t in &s.tasks {
            assert!(
                t.max_error.is_finite(),
                "segment {} task `{}`: {}",
                s.index,
                t.task,
                t.max_error
            );
        }
    }
}
