//! End to end: `agimus run` on the bundled examples writes a `report.html` within its size
//! target (UR5 < 2 MB, Talos < 8 MB), and headless Chromium opens the Talos report
//! through the DevTools protocol: the page's self-test (`agimusReport.selfTest()` in
//! `report/replay.js`) finds the 3-D canvas not blank, two frames at different times
//! differing, and every plotted series named in its plot's legend; no console error nor
//! uncaught exception. It prints the replay's frame rate measured with
//! requestAnimationFrame timing over 2 s of playback (a figure, not an assertion: speed is
//! measured, not tested). Without Chromium the browser part is skipped, except under
//! `CI=true`, where it fails. `AGIMUS_REPORT_SCREENSHOT=PATH` saves a screenshot.

#[path = "browser/devtools.rs"]
mod devtools;
#[path = "support/websocket.rs"]
mod websocket;

use std::path::{Path, PathBuf};
use std::process::Command;

fn run_example(name: &str) -> PathBuf {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let out = std::env::temp_dir().join(format!("agimus-report-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&out);
    let status = Command::new(env!("CARGO_BIN_EXE_agimus"))
        .current_dir(root)
        .args(["run", "--quiet"])
        .arg(root.join("examples").join(name).join("task.yaml"))
        .arg("-o")
        .arg(&out)
        .output()
        .expect("agimus runs");
    assert!(
        status.status.success(),
        "agimus run {name}: {}",
        String::from_utf8_lossy(&status.stderr)
    );
    out
}

fn report_size(dir: &Path) -> u64 {
    std::fs::metadata(dir.join("report.html"))
        .expect("report.html written")
        .len()
}

#[test]
fn the_ur5_report_is_under_2_mb() {
    let dir = run_example("ur5-pick-place");
    let size = report_size(&dir);
    println!("UR5 report.html: {size} bytes");
    assert!(size < 2_000_000, "{size} bytes");
    let html = std::fs::read_to_string(dir.join("report.html")).unwrap();
    assert!(html.contains("id=\"replay-data\"") && html.contains("artifact sha256"));
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn the_talos_report_replays_in_headless_chromium() {
    let dir = run_example("talos-box-flip");
    let size = report_size(&dir);
    println!("Talos report.html: {size} bytes");
    assert!(size < 8_000_000, "{size} bytes");
    let Some(chromium) = devtools::chromium() else {
        assert!(
            !devtools::in_ci(),
            "CI=true and no Chromium: the browser check cannot run"
        );
        println!("note: no Chromium, the browser check is skipped");
        return;
    };
    let mut browser = devtools::Browser::start(&chromium, &dir.join("profile"), 1200, 900);
    browser.open(
        &format!("file://{}", dir.join("report.html").display()),
        "window.agimusReport",
    );
    let text = browser.evaluate("window.agimusReport.selfTest()", true);
    let result: serde_json::Value =
        serde_json::from_str(text.as_str().expect("the self-test answers a string")).unwrap();
    println!("self-test: {result}");
    let errors = result["errors"].as_array().expect("errors listed");
    assert!(errors.is_empty(), "page errors: {errors:?}");
    assert!(
        browser.console_errors.is_empty(),
        "console errors: {:?}",
        browser.console_errors
    );
    let pixels = result["pixels"].as_f64().expect("pixels counted");
    let drawn = result["nonBackground"].as_f64().unwrap();
    let differing = result["differing"].as_f64().unwrap();
    assert!(
        drawn > 0.02 * pixels,
        "the canvas is blank: {drawn} of {pixels} pixels drawn"
    );
    assert!(
        differing > 0.002 * pixels,
        "the frames at 20 % and 80 % of the run are alike: {differing} pixels differ"
    );
    let legend = &result["legend"];
    assert!(
        legend["series"].as_u64().unwrap() > 50,
        "few series plotted: {legend}"
    );
    assert_eq!(legend["problems"], serde_json::json!([]), "{legend}");
    println!(
        "replay frame rate (requestAnimationFrame, 2 s of playback): {:.1} frames/s, worst frame {:.1} ms",
        result["fps"].as_f64().unwrap(),
        result["worstFrameMs"].as_f64().unwrap()
    );
    if let Some(path) = std::env::var_os("AGIMUS_REPORT_SCREENSHOT") {
        browser.evaluate(
            "(function () { var r = window.agimusReport.replay; r.setTime(r.t0 + 0.45 * (r.t1 - r.t0)); document.getElementById('replay').scrollIntoView(); return true; })()",
            false,
        );
        std::fs::write(&path, browser.screenshot()).unwrap();
        println!("screenshot: {}", Path::new(&path).display());
    }
    drop(browser);
    let _ = std::fs::remove_dir_all(&dir);
}
