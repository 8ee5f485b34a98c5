//! Conventions of the command line: `--color always|never|auto` with `NO_COLOR`, and the
//! completion scripts and manual page generated from the command definitions.

mod cli_common;

use cli_common::{root, scratch_in, text};
use std::process::Command;

fn agimus_env(args: &[&str], no_color: Option<&str>) -> std::process::Output {
    let mut c = Command::new(env!("CARGO_BIN_EXE_agimus"));
    c.args(args).current_dir(root()).env_remove("NO_COLOR");
    if let Some(v) = no_color {
        c.env("NO_COLOR", v);
    }
    c.output().expect("the agimus binary runs")
}

#[test]
fn colour_follows_the_flag_and_no_color() {
    let dir = scratch_in("cli-conventions", "colour");
    let task = dir.join("task.yaml");
    std::fs::write(
        &task,
        "version: 1\nname: x\nrobots: {r: {urdf: missing.urdf}}\nbogus: 1\n",
    )
    .unwrap();
    let task = task.to_str().unwrap();
    let escape = |out: &std::process::Output| text(&out.stderr).contains('\u{1b}');
    let always = agimus_env(&["--color", "always", "check", task], None);
    assert_eq!(always.status.code(), Some(2));
    assert!(escape(&always), "{}", text(&always.stderr));
    // NO_COLOR does not override an explicit choice.
    assert!(escape(&agimus_env(
        &["check", task, "--color", "always"],
        Some("1")
    )));
    for (args, no_color) in [
        (vec!["--color", "never", "check", task], None),
        (vec!["check", task], Some("1")),
        (vec!["check", task], None), // auto, stderr is a pipe
    ] {
        let out = agimus_env(&args, no_color);
        assert_eq!(out.status.code(), Some(2));
        assert!(!text(&out.stderr).is_empty());
        assert!(
            !escape(&out),
            "{args:?} {no_color:?}: {}",
            text(&out.stderr)
        );
    }
    let bad = agimus_env(&["--color", "sometimes", "check", task], None);
    assert_eq!(bad.status.code(), Some(2));
}

#[test]
fn completions_and_the_man_page_come_from_the_command_definitions() {
    for (shell, marker) in [
        ("bash", "_agimus()"),
        ("zsh", "#compdef agimus"),
        ("fish", "complete -c agimus"),
    ] {
        let out = agimus_env(&["completions", shell], None);
        assert!(out.status.success(), "{shell}: {}", text(&out.stderr));
        let script = text(&out.stdout);
        assert!(script.contains(marker), "{shell}: {script}");
        for sub in ["run", "plan", "completions", "man"] {
            assert!(script.contains(sub), "{shell} lacks {sub}");
        }
    }
    let out = agimus_env(&["man"], None);
    assert!(out.status.success());
    let page = text(&out.stdout);
    assert!(page.contains(".TH agimus 1"), "{page}");
    for sub in ["check", "compile", "plan", "run", "completions"] {
        assert!(page.contains(sub), "the page lists {sub}");
    }
    assert!(page.contains("color"), "global options are documented");
}
