//! The opaque blocks hold their objects (the compile-time assertions of the
//! crate say so too) and waste little room: on the host the objects are at
//! their largest (64-bit `usize`, the `alloc` variant of the disturbance).
#[test]
fn blocks_fit_their_objects() {
    for (name, object, block) in auv_ffi::object_sizes() {
        println!("{name}: object {object} B, block {block} B");
        assert!(object <= block, "{name}: {object} > {block}");
        assert!(block - object <= 160, "{name}: {block} B for {object} B");
    }
}
