//! The extremes suite (issue 10 item 4). The cases live in the library
//! (`voxen::quality::extremes`), shared with `voxen bench quality --extremes`, which prints the
//! same figures; here each case runs under validation + synchronization validation and every
//! figure must lie within its stated tolerance, with no validation message. Both voxelize the
//! demo at 1024 along its longest side and check the limit errors; a true 1024×1024×1024 (8 GiB
//! of volume images) is timed only by the bench, where the device's per-image limit allows it.
//! Also: planes 1 mm apart at 10 km at several near planes in `tests/precision.rs`, the CPU
//! DDA's axis-parallel and grazing rays in `tests/voxel_dda.rs`, NaN / fp16 overflow into
//! bloom on a synthetic input in `tests/post_effects.rs`.
mod common;
use voxen::quality::extremes::{self, Options};

fn check(prefix: &str) {
    let Some(gpu) = common::gpu() else { return };
    let cases = extremes::select(prefix);
    assert!(!cases.is_empty(), "no case {prefix}");
    let mut failed = Vec::new();
    for case in cases {
        let outcomes = extremes::run_case(&gpu, case, &Options::default()).unwrap_or_else(|e| panic!("{}: {e:#}", case.name));
        for o in outcomes {
            eprintln!("{}: {}", case.name, o.line());
            if !o.passed() {
                failed.push(o.line());
            }
        }
    }
    common::assert_clean(&gpu);
    assert!(failed.is_empty(), "out of tolerance:\n{}", failed.join("\n"));
}

#[test]
fn camera_1e7_from_origin_and_sub_mm_motion() {
    check("precision.far_from_origin");
    check("precision.sub_mm_motion");
}

#[test]
fn near_plane_1e_3_far_geometry_and_1mm_at_10km() {
    check("precision.near_plane");
}

#[test]
fn gpu_dda_axis_parallel_and_grazing_rays() {
    check("voxels.gpu_dda");
}

#[test]
fn gpu_voxelize_1024_or_the_device_limit() {
    check("voxels.gpu_voxelize_1024");
}

#[test]
fn non_finite_and_fp16_overflow_at_every_hdr_pass_input() {
    check("hdr.non_finite_inputs");
}

#[test]
fn huge_intensities_and_black_or_nan_frames_do_not_poison_auto_exposure() {
    check("hdr.exposure");
}

#[test]
fn thousands_of_lights_zero_range_lights_and_a_light_at_the_eye() {
    check("lights.");
}

#[test]
fn degenerate_meshes_nodes_and_normal_maps() {
    check("meshes.");
}

#[test]
fn degenerate_targets_1x1_4096x1_1x4096() {
    check("targets.");
}

/// The figures fail where they should: a case that measured out of tolerance is reported.
#[test]
fn outcome_verdicts() {
    use extremes::{Bound, Outcome};
    assert!(Outcome::new("a", "m", 0.0, Bound::AtMost(0.0)).passed());
    assert!(!Outcome::new("a", "m", 1.0, Bound::AtMost(0.0)).passed());
    assert!(!Outcome::new("a", "m", 0.5, Bound::AtLeast(0.99)).passed());
    let mut o = Outcome::new("a", "m", 0.0, Bound::AtMost(0.0));
    o.validation = 1;
    assert!(!o.passed() && o.line().contains("FAIL"));
}
