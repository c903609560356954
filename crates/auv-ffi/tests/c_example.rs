//! The C example (examples/c/closed_loop.c) compiles with the system C
//! compiler under `-Wall -Wextra -Werror` against the committed header and
//! this crate's staticlib, and its closed loop converges (the program exits
//! non-zero otherwise: |y1| < 0.1 m over the last 10 s of 60 s, a rejected
//! gain named "k1", a NaN measurement refused; then the f32 ILOS loop,
//! |y1| < 0.1 m over the last 10 s of 200 s, bad `beta_max` and `guidance`
//! named).
use std::path::{Path, PathBuf};
use std::process::Command;

/// `<target>/<profile>` of this test binary (`<target>/<profile>/deps/…`).
fn profile_dir() -> PathBuf {
    let exe = std::env::current_exe().expect("current_exe");
    exe.parent()
        .and_then(Path::parent)
        .expect("target dir")
        .to_path_buf()
}

#[test]
fn c_example_runs_a_converging_closed_loop() {
    let crate_dir = Path::new(env!("CARGO_MANIFEST_DIR"));
    let root = crate_dir.join("../..");
    let profile_dir = profile_dir();
    let target_dir = profile_dir.parent().expect("target").to_path_buf();
    let release = profile_dir.file_name().is_some_and(|n| n == "release");
    // The staticlib of this crate (a test build makes the rlib only).
    let mut cargo = Command::new(env!("CARGO"));
    cargo.args(["build", "--quiet", "-p", "auv-ffi", "--lib", "--target-dir"]);
    cargo.arg(&target_dir).current_dir(&root);
    if release {
        cargo.arg("--release");
    }
    assert!(
        cargo.status().expect("cargo").success(),
        "cargo build of the staticlib"
    );
    let lib = profile_dir.join("libauv_ffi.a");
    assert!(lib.exists(), "{} missing", lib.display());

    let exe = profile_dir.join("closed_loop_c");
    let cc = std::env::var("CC").unwrap_or_else(|_| "cc".into());
    let status = Command::new(cc)
        .args(["-std=c11", "-Wall", "-Wextra", "-Werror", "-O1", "-I"])
        .arg(crate_dir.join("include"))
        .arg(root.join("examples/c/closed_loop.c"))
        .arg(&lib)
        .args(["-lm", "-lpthread", "-ldl", "-o"])
        .arg(&exe)
        .status()
        .expect("cc");
    assert!(status.success(), "cc -Wall -Wextra -Werror failed");
    let out = Command::new(&exe).output().expect("run the example");
    let stdout = String::from_utf8_lossy(&out.stdout);
    println!("{stdout}{}", String::from_utf8_lossy(&out.stderr));
    assert!(out.status.success(), "the C closed loop failed");
    // 6000 ticks, the law run on all but the one whose measurement dropped.
    assert!(stdout.contains("ticks 5999"), "{stdout}");
    // The late |y1| a line of the example prints.
    let late = |prefix: &str| -> f64 {
        stdout
            .lines()
            .find(|l| l.starts_with(prefix))
            .and_then(|l| l.rsplit("last 10 s ").next())
            .and_then(|t| t.split_whitespace().next())
            .and_then(|v| v.parse().ok())
            .expect("the example prints its late |y1|")
    };
    // docs/firmware.md: below 1e-6 m over the last 10 s.
    let worst = late("ticks ");
    assert!(worst < 1e-6, "max |y1| over the last 10 s = {worst} m");
    // The f32 ILOS loop, 200 s: all 20000 ticks ran the law; docs/firmware.md:
    // below 0.05 m over the last 10 s (3.6e-2 m measured: the defaults' slow
    // cross-track loop is still settling).
    assert!(stdout.contains("los ticks 20000"), "{stdout}");
    let worst = late("los ticks ");
    assert!(worst < 0.05, "LOS: max |y1| over the last 10 s = {worst} m");
}
