//! Meshed terrain, GPU culling (compute): one invocation per chunk slot tests the chunk's AABB
//! against the view frustum and writes its six indirect draw commands (one per face direction,
//! instanceCount 0 when culled or when the face direction points away from the eye for the
//! whole chunk). `cull_chunk` is the same test on the CPU (the reference the tests compare the
//! read-back arguments with).
#![deny(unsafe_code)]
use crate::gpu_types::{TerrainChunkGpu, TerrainCullPush, TerrainDrawPush};
use crate::graph::{Buffer, Graph, Handle, PassId};
use crate::scene::frustum::Frustum;
use crate::shaders::gen::terrain_cull_comp as sh;
use crate::shaders::ShaderLibrary;
use crate::vk::{GfxResult, Gpu, PassKind, Pipeline};
use glam::{DVec3, Mat4};

pub struct TerrainCullPass {
    pipeline: Pipeline,
}

pub struct TerrainCullInputs<'h> {
    /// The chunk table (one `TerrainChunkGpu` per slot).
    pub table: &'h Handle<Buffer>,
    /// The indirect arguments (6 commands of 16 bytes per slot), overwritten.
    pub indirect: &'h mut Handle<Buffer>,
    pub slots: u32,
    pub push: TerrainCullPush,
}

/// The arguments are written into `TerrainCullInputs::indirect` (its new version).
pub struct TerrainCullOutputs;

/// The eye in terrain voxels: its voxel and the position within it.
pub fn eye_split(t: DVec3) -> ([i32; 4], [f32; 3]) {
    let f = t.floor();
    let i = [f.x, f.y, f.z].map(|v| v.clamp(-1e9, 1e9) as i32);
    (
        [i[0], i[1], i[2], 0],
        [(t.x - f.x) as f32, (t.y - f.y) as f32, (t.z - f.z) as f32],
    )
}

/// Push constants of the cull for a camera-relative `view_proj` and the eye at terrain point
/// `eye_t` (terrain voxels): the frustum's planes (left, right, bottom, top, near; the far plane
/// is infinite) taken from world (x, y, z) = (tx, tz, -ty) x `voxel_size` into eye-relative
/// terrain voxels: n_t = voxel_size (n.x, -n.z, n.y), d unchanged.
pub fn cull_push(view_proj: &Mat4, eye_t: DVec3, voxel_size: f64, chunk: u32, slots: u32, face_cull: bool) -> TerrainCullPush {
    let f = Frustum::from_relative_view_proj(view_proj, DVec3::ZERO, true);
    let mut planes = [[0.0f32; 4]; 5];
    for (p, w) in planes.iter_mut().zip(f.planes().iter()) {
        *p = terrain_plane(*w, voxel_size);
    }
    let (eye, frac) = eye_split(eye_t);
    TerrainCullPush { planes, eye, frac: [frac[0], frac[1], frac[2], chunk as f32], params: [slots, face_cull as u32, 0, 0] }
}

/// Push constants of the shadow maps' cull (no face-direction test): the four side planes of
/// the union of the atlas cells' light frusta, so chunks outside every cell (the far LOD
/// rings) are skipped. The cells of the sun's map and cascades share its orientation: each
/// side's planes are parallel, and the union keeps the farthest out. Cells whose sides are not
/// parallel (spot lights) or no cells: no planes (every chunk). `cells` are relative to the
/// world point whose terrain point is `origin_t`. There is no near plane: casters in front of a
/// cell's near plane still cast. With orthographic cells only (the sun's), faces turned away
/// from the light are skipped too.
pub fn shadow_cull_push(cells: &[Mat4], origin_t: DVec3, voxel_size: f64, chunk: u32, slots: u32) -> TerrainCullPush {
    let (eye, frac) = eye_split(origin_t);
    let mut push = TerrainCullPush { eye, frac: [frac[0], frac[1], frac[2], chunk as f32], params: [slots, 0, 0, 0], ..Default::default() };
    let frusta: Vec<Frustum> = cells.iter().map(|m| Frustum::from_relative_view_proj(m, DVec3::ZERO, true)).collect();
    let Some(first) = frusta.first() else { return push };
    let mut sides = [first.planes()[0], first.planes()[1], first.planes()[2], first.planes()[3]];
    for f in &frusta[1..] {
        for (side, p) in sides.iter_mut().zip(f.planes()) {
            if side.truncate().dot(p.truncate()) < 0.9999 {
                return push;
            }
            side.w = side.w.max(p.w);
        }
    }
    for (p, w) in push.planes.iter_mut().zip(sides) {
        *p = terrain_plane(w, voxel_size);
    }
    // Orthographic cells (the sun's): only faces turned towards the light can be the nearest
    // surface of the closed terrain, so the others are skipped (params.y = 2).
    if let Some(d) = light_travel(&cells[0]).filter(|_| cells.iter().all(|m| m.row(3) == glam::Vec4::W)) {
        // a direction: the plane mapping's normal part (its scale does not matter to the sign test)
        push.planes[4] = terrain_plane(d.extend(0.0), 1.0);
        push.params[1] = 2;
    }
    push
}

/// World plane `w` (n.p + d, p in world units) as a plane in terrain voxels: world (x, y, z) =
/// (tx, tz, -ty) x `voxel_size`, so n_t = voxel_size (n.x, -n.z, n.y), d unchanged.
fn terrain_plane(w: glam::DVec4, voxel_size: f64) -> [f32; 4] {
    [(w.x * voxel_size) as f32, (-w.z * voxel_size) as f32, (w.y * voxel_size) as f32, w.w as f32]
}

/// The direction of travel (world) of the light of orthographic cell `m` (standard depth, 0 at
/// the near plane): perpendicular to the cell's x and y rows, towards increasing depth.
fn light_travel(m: &Mat4) -> Option<DVec3> {
    let m = m.as_dmat4();
    let d = m.row(0).truncate().cross(m.row(1).truncate()).try_normalize()?;
    Some(if m.row(2).truncate().dot(d) < 0.0 { -d } else { d })
}

/// The draw's push constants for the same eye (`lod_tint`: the LOD debug tint).
pub fn draw_push(eye_t: DVec3, voxel_size: f64, lod_tint: bool) -> TerrainDrawPush {
    let (mut eye, frac) = eye_split(eye_t);
    eye[3] = lod_tint as i32;
    TerrainDrawPush { eye, frac: [frac[0], frac[1], frac[2], voxel_size as f32] }
}

/// CPU reference of `terrain_cull.comp` for one slot: its six commands (vertexCount,
/// instanceCount, firstVertex, firstInstance), and the smallest |plane distance| of the test
/// (a chunk touching a plane within rounding may go either way on another processor).
pub fn cull_chunk(p: &TerrainCullPush, slot: u32, c: &TerrainChunkGpu) -> ([[u32; 4]; 6], f32) {
    let lo: [f32; 3] = std::array::from_fn(|a| (c.min[a] - p.eye[a]) as f32 - p.frac[a]);
    let hi: [f32; 3] = std::array::from_fn(|a| lo[a] + p.frac[3] * (1u32 << c.counts[7]) as f32);
    let mut visible = c.min[3] != 0;
    let mut closest = f32::INFINITY;
    let light = p.params[1] == 2;
    for pl in &p.planes[..if light { 4 } else { 5 }] {
        let pv: [f32; 3] = std::array::from_fn(|a| if pl[a] >= 0.0 { hi[a] } else { lo[a] });
        let dist = pl[0] * pv[0] + pl[1] * pv[1] + pl[2] * pv[2] + pl[3];
        closest = closest.min(dist.abs());
        if dist < 0.0 {
            visible = false;
        }
    }
    let mut first = c.counts[0];
    let mut out = [[0u32; 4]; 6];
    for (f, cmd) in out.iter_mut().enumerate() {
        let n = c.counts[1 + f];
        let a = f / 2;
        let toward = match (light, f % 2 == 1) {
            (true, true) => p.planes[4][a] <= 0.0,
            (true, false) => p.planes[4][a] >= 0.0,
            (false, true) => lo[a] < 0.0,
            (false, false) => hi[a] > 0.0,
        };
        let draw = visible && n > 0 && (p.params[1] == 0 || toward);
        *cmd = [n * 6, draw as u32, first * 6, slot];
        first += n;
    }
    (out, closest)
}

impl TerrainCullPass {
    pub fn new(gpu: &Gpu, shaders: &ShaderLibrary) -> GfxResult<Self> {
        Ok(Self { pipeline: Pipeline::compute(gpu, "terrain_cull", &shaders.get(sh::FILE)?)? })
    }

    pub fn add<'a>(&'a self, g: &mut Graph<'a>, i: TerrainCullInputs<'_>) -> TerrainCullOutputs {
        let (push, groups) = (i.push, i.slots.div_ceil(64));
        g.pass(PassId::Other("terrain_cull"), PassKind::Compute)
            .storage_read(sh::CHUNKS, i.table)
            .storage_write(sh::DRAWS, i.indirect)
            .record(move |ctx| {
                ctx.bind(&self.pipeline)?;
                ctx.rec.push_constants(&self.pipeline, bytemuck::bytes_of(&push))?;
                ctx.rec.dispatch(groups, 1, 1);
                Ok(())
            });
        TerrainCullOutputs
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use glam::camera::rh::proj::directx as proj;
    use glam::camera::rh::view::look_at_mat4;
    use glam::Vec3;

    fn chunk_at(min: [i32; 3], level: u32) -> TerrainChunkGpu {
        TerrainChunkGpu { min: [min[0], min[1], min[2], 1], counts: [0, 1, 1, 1, 1, 1, 1, level] }
    }
    fn drawn(p: &TerrainCullPush, c: &TerrainChunkGpu) -> bool {
        cull_chunk(p, 0, c).0.iter().any(|cmd| cmd[1] == 1)
    }

    #[test]
    fn the_shadow_cull_keeps_chunks_in_any_cascade_and_skips_the_far_rings() {
        // Two cascades of one sun straight down (same orientation), 20 m and 60 m wide, around
        // the origin; voxels of 0.25 m, chunks of 16 voxels (4 m).
        let view = look_at_mat4(Vec3::new(0.0, 50.0, 0.0), Vec3::ZERO, Vec3::Z);
        let cells = [proj::orthographic(-10.0, 10.0, -10.0, 10.0, 0.1, 100.0) * view, proj::orthographic(-30.0, 30.0, -30.0, 30.0, 0.1, 100.0) * view];
        let p = shadow_cull_push(&cells, DVec3::ZERO, 0.25, 16, 4);
        // inside the wide cascade (x = 100 voxels = 25 m), below the camera, a 64-voxel coarse
        // chunk straddling its edge: drawn; 50 m east, and a coarse chunk beyond: skipped
        assert!(drawn(&p, &chunk_at([0, 0, 0], 0)));
        assert!(drawn(&p, &chunk_at([100, -20, 0], 0)));
        assert!(drawn(&p, &chunk_at([96, 0, 0], 2)));
        assert!(!drawn(&p, &chunk_at([200, 0, 0], 0)));
        assert!(!drawn(&p, &chunk_at([0, 130, 0], 0)));
        assert!(!drawn(&p, &chunk_at([256, 256, 0], 3)));
        // high above or deep below the cells' near/far: still casts (no near plane)
        assert!(drawn(&p, &chunk_at([0, 0, 4000], 0)));
        // the sun shines straight down (travel -y world = -z terrain): +z faces (index 5) are
        // drawn, -z faces (4) and nothing else turned away; sides are edge-on: kept
        let cmds = cull_chunk(&p, 0, &chunk_at([0, 0, 0], 0)).0;
        assert_eq!(cmds.map(|c| c[1]), [1, 1, 1, 1, 0, 1]);
        // a spot light's perspective cell beside them: no planes, every chunk
        let spot = proj::perspective(1.0, 1.0, 0.1, 50.0) * look_at_mat4(Vec3::new(5.0, 5.0, 5.0), Vec3::ZERO, Vec3::Y);
        let all = shadow_cull_push(&[cells[0], spot], DVec3::ZERO, 0.25, 16, 4);
        assert!(drawn(&all, &chunk_at([2560, 0, 0], 3)));
        assert_eq!(cull_chunk(&all, 0, &chunk_at([0, 0, 0], 0)).0.map(|c| c[1]), [1; 6], "no face test with a spot cell");
        // an oblique sun (travel +x, -y world): faces -x and +y world (terrain -x, +z) are lit
        let view = look_at_mat4(Vec3::new(-30.0, 30.0, 0.0), Vec3::ZERO, Vec3::Y);
        let oblique = shadow_cull_push(&[proj::orthographic(-30.0, 30.0, -30.0, 30.0, 0.1, 100.0) * view], DVec3::ZERO, 0.25, 16, 4);
        assert_eq!(cull_chunk(&oblique, 0, &chunk_at([0, 0, 0], 0)).0.map(|c| c[1]), [1, 0, 1, 1, 0, 1]);
        assert!(drawn(&shadow_cull_push(&[], DVec3::ZERO, 0.25, 16, 4), &chunk_at([2560, 0, 0], 3)));
    }
}
