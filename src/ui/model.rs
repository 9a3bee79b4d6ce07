//! What the developer tools see and change each frame (`ToolModel`), and what they ask the
//! viewer to do (`UiAction`).
#![deny(unsafe_code)]
use crate::graph::PassId;
use crate::scene::Scene;
use crate::settings::RenderSettings;
use crate::shaders::ShaderSource;
use std::path::PathBuf;

/// What the user asked for this frame.
#[derive(Clone, Debug, PartialEq)]
pub enum UiAction {
    LoadScene(PathBuf),
    /// Replace the scene with an empty one (no meshes, lights or volumes; one camera).
    ClearScene,
    RecompileShaders,
    /// Recompile one shader file (the Shaders tool's per-file Reload).
    ReloadShader(String),
    /// Open a shader's source in the user's editor ($VISUAL, $EDITOR, else xdg-open).
    OpenShader(PathBuf),
    Screenshot,
    Shutdown,
    /// Re-voxelize the scene's meshes (GPU voxel source, on-demand mode).
    Revoxelize,
    /// Keep (or stop keeping) a report of each executed frame graph for the render-graph view.
    CaptureGraph(bool),
    /// A material's parameters changed: re-upload the material table (no scene reload).
    MaterialsChanged,
    /// The Textures tool removed unused texture `0` from the scene (`Scene::remove_texture`):
    /// the GPU copy renumbers the later ones.
    TextureRemoved(usize),
    /// The Volume tool's transfer-function editor changed the transfer function (it replaces
    /// a `--tf` file's or the colour map's).
    SetTransferFunction(crate::scene::transfer::TransferFunction),
    /// The HDR & Color tool loaded a LUT strip (`texels`: the decoded 16^3 LUT of `path`); the
    /// viewer uploads it in place of the current one.
    LoadLut { path: PathBuf, texels: crate::render::post_assets::LutTexels },
    /// The Voxel edit tool: a press on the view at `ndc` (Vulkan NDC, y down, -1..1) applies
    /// the brush (`ToolModel::voxel_edit`) to the voxel picked there; `drag`: the pointer moved
    /// there with the button held (the stroke goes on, one undo entry for all of it).
    EditVoxels { ndc: [f32; 2], drag: bool },
    UndoVoxelEdit,
    RedoVoxelEdit,
    /// Save the edited world to / load it from a MagicaVoxel `.vox` (`voxel::io::vox_world`).
    SaveVox(PathBuf),
    LoadVox(PathBuf),
}

/// One frame's view of the engine for the tools.
pub struct ToolModel<'a> {
    pub fps: f32,
    pub frame_ms: f32,
    pub device: &'a str,
    pub gpu_timings: &'a [(PassId, f64)],
    pub cpu_timings: &'a [(PassId, f64)],
    pub culled: &'a [PassId],
    pub draws: usize,
    /// Mesh instances of the scene, and those inside the main camera's frustum (not culled).
    pub instances: usize,
    pub visible_instances: usize,
    /// Where the GPU voxelizer's grid is (None while it has none; `ui::helpers` then shows
    /// where it would be).
    pub voxelizer_grid: Option<crate::voxel::voxelize::GridMapping>,
    pub settings: &'a mut RenderSettings,
    pub scene: &'a mut Scene,
    /// Changes whenever the viewer replaces the scene (load, clear): thumbnail caches key on it.
    pub scene_generation: u64,
    pub scene_path: &'a mut String,
    /// Messages shown by the Scene tool (loading, saving, errors); tools may add to it.
    pub status: &'a mut Vec<String>,
    pub shaders: Vec<(String, ShaderSource)>,
    pub shader_errors: Vec<(String, String)>,
    /// The folder hot reload watches (None: built-in shaders only).
    pub shader_dir: Option<PathBuf>,
    pub validation_errors: usize,
    pub actions: &'a mut Vec<UiAction>,
    /// The last executed frame graph (while `graph_capture` is on).
    pub graph: Option<&'a crate::graph::GraphReport>,
    pub graph_capture: bool,
    /// The Voxel edit tool's brush and file path, and what the viewer reports back (undo /
    /// redo depths, the editable world).
    pub voxel_edit: &'a mut crate::voxel::edit::EditorState,
    /// The ShadowMap tool's preview of the shadow atlas (once a frame rendered it).
    pub shadow_preview: Option<ShadowPreviewView>,
}

/// The renderer's shadow preview image as an egui user texture: `tiles` square tiles side by
/// side, the first `labels.len()` of them showing the atlas cells `labels` names.
#[derive(Clone, Debug)]
pub struct ShadowPreviewView {
    pub texture: egui::TextureId,
    pub labels: Vec<String>,
    pub tiles: u32,
    /// Whether the last frame wrote it (false: no shadow map now; the tiles are the last ones).
    pub current: bool,
}
