//! `include/auvpath.h` is what cbindgen generates from this crate today.
//! Regenerate with `AUVPATH_UPDATE_HEADER=1 cargo test -p auv-ffi --test header`.
use std::path::Path;

#[test]
fn header_is_current() {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR"));
    let config = cbindgen::Config::from_file(dir.join("cbindgen.toml")).expect("cbindgen.toml");
    let mut generated = Vec::new();
    cbindgen::Builder::new()
        .with_crate(dir)
        .with_config(config)
        .generate()
        .expect("cbindgen failed")
        .write(&mut generated);
    let generated = String::from_utf8(generated).expect("utf-8");
    let path = dir.join("include/auvpath.h");
    if std::env::var_os("AUVPATH_UPDATE_HEADER").is_some() {
        std::fs::write(&path, &generated).expect("write header");
    }
    let committed = std::fs::read_to_string(&path).unwrap_or_default();
    assert!(
        committed == generated,
        "include/auvpath.h is stale: run AUVPATH_UPDATE_HEADER=1 cargo test -p auv-ffi --test header"
    );
}
