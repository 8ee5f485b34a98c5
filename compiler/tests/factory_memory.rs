//! Peak memory of the 4 grippers x 5 objects x 2 handles case (80,741 states, 374,821
//! transitions; HPP: 11.3 s, 3.5 GB for the structure): the full compilation (graph,
//! constraints, controllers) must stay under 1 GB of peak RSS (Linux `VmHWM`). This file
//! holds a single test so that the process measures only it.

use std::time::Instant;

use agimus_compiler::factory::fixtures;
use agimus_compiler::{compile_ir, CompileOptions};

fn vm_hwm_kib() -> Option<u64> {
    let status = std::fs::read_to_string("/proc/self/status").ok()?;
    let line = status.lines().find(|l| l.starts_with("VmHWM:"))?;
    line.split_whitespace().nth(1)?.parse().ok()
}

#[test]
fn synthetic_4x5x2_compiles_under_one_gigabyte() {
    let ir = fixtures::synthetic(4, 5, 2);
    let start = Instant::now();
    let compiled = compile_ir(&ir, &CompileOptions::default()).unwrap();
    let elapsed = start.elapsed();
    assert_eq!(compiled.summary.states, 80_741);
    assert_eq!(compiled.summary.transitions, 374_821);
    let Some(peak) = vm_hwm_kib() else {
        assert!(
            std::env::var("CI").map_or(true, |v| v != "true"),
            "no /proc/self/status: the peak RSS cannot be measured"
        );
        eprintln!("no /proc/self/status: peak RSS not measured");
        return;
    };
    eprintln!(
        "4x5x2: {} states, {} transitions, {} controllers in {:.3} s, peak RSS {:.1} MiB",
        compiled.summary.states,
        compiled.summary.transitions,
        compiled.summary.controllers,
        elapsed.as_secs_f64(),
        peak as f64 / 1024.0
    );
    assert!(peak < 1024 * 1024, "peak RSS {peak} KiB");
}
