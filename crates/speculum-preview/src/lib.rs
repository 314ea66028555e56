//! # speculum-preview
//!
//! Bird's-eye diagrams of mirror scenes, drawn with tiny-skia: the eye and
//! its view wedge, the mirrors (with a tick on the reflecting side), the
//! objects' footprints, the virtual eyes of a reflection [`Plan`](speculum::plan::Plan) with the
//! wedge each sees through its mirror, the candidates the plan pruned, and
//! sample rays followed through their bounces. It is the lecture's "trick
//! (bird's eye view)", made from any scene and any plan.
//!
//! - [`Diagram::build`] lays out everything as geometry (ground coordinates
//!   in world units), so that it can be checked without pixels;
//!   [`Diagram::draw`] draws it into a [`Pixmap`];
//!   [`render_diagram`] does both; [`write_png`] writes the file atomically.
//! - Sphere mirrors and water surfaces are drawn too ([`SphereMirrorMark`],
//!   [`WaterMark`]), with the reflection point P and the virtual vertex V
//!   (from the core's [`speculum::sphere_reflection_point`]) of each
//!   object's reference point in each sphere mirror.
//! - [`SampleRay`]s are the reference tracer's paths
//!   ([`speculum_scene::Traced`]: its bounces and its last hit), so they
//!   follow sphere mirrors and water as they follow planar mirrors, and end
//!   the way the tracer says ([`speculum_scene::RayStop`]).
//! - Portals are drawn too ([`PortalMark`]: a footprint in their own
//!   colour, a tick on the front, the id, a dashed arrow from each entry to
//!   its exit), and the plan's passes through them: the virtual eye behind
//!   the exit (a diamond), its wedge through the exit, its path with the
//!   portal named by id (`E''A[blue]`). Sample rays jump from the entry to
//!   the exit, as the tracer's do.
//! - [`Mode`]: [`Mode::Plan`] (the whole pass tree), [`Mode::Viewpoint`]
//!   (the lecture's Figure 54: the eye mirrored behind each first-level
//!   mirror) and [`Mode::Scene`] (Figure 55: the scene mirrored through
//!   each first-level mirror, drawn faintly).
//!
//! ## Conventions
//!
//! ```text
//! projection   orthographic onto a ground plane (ViewAxis); default Top:
//!              looking down -y, world x to the right, world -z up the page
//! ground       (u, v) in world units, u right, v up the page
//! page         pixels, origin top-left, y down; the view rectangle (fitted to
//!              everything drawn plus a 6% margin, or given) is scaled
//!              uniformly into the area left of the legend panel
//! mirrors      named A, B, ..., Z, AA, AB, ... by index in the scene's `mirrors`
//! portals      named by id in brackets, [blue]
//! virtual eyes E', E'', E''', E⁴, ... by depth (reflections and passages), with
//!              their path (E''AB, E''A[blue]) and coloured by depth
//! ```
//!
//! The virtual eyes are the plan's (the core's planner); the mirror planes
//! are the scene's ([`speculum_scene::SceneMirror::plane`]); the reflection of
//! the scene uses the core's [`speculum::reflect_point`], its motion
//! through a portal the core's [`speculum::portal_transform`]; the sample
//! rays are the tracer's; nothing here re-derives them.
//!
//! Text is DejaVu Sans (the `dejavu` crate), rasterised by ab_glyph and
//! blended with integer arithmetic, so a diagram is the same to the pixel on
//! every machine (the golden-image tests rely on it).
//!
//! ## Modules
//!
//! Imports point down this table, never up:
//!
//! ```text
//! output          render_diagram, PNG encoding and atomic writing
//! draw            Diagram::draw: the layers in order on one canvas
//! layers/         one function per layer, in drawing order (layers::LAYERS)
//! legend          the legend panel (the last layer)
//! sheet           the diagram and its page as the layers read them
//! canvas          drawing primitives (lines, fills, circles, labels) on a pixmap
//! palette, text   colours; the embedded font
//! diagram         Diagram::build: everything drawn, as ground geometry
//! rays, curved    sample rays from the tracer; sphere-mirror and water marks
//! portal          portal marks and the portal motions X_AB, X_BA
//! footprint, wedge, projection, label, options, error
//!                 outlines, wedges, the page transform, names, options, errors
//! ```
//!
//! ## Example
//!
//! ```
//! use speculum_preview::{Diagram, DiagramOptions, Mode};
//! use speculum_scene::{PlanOptions, Scene};
//!
//! let scene = Scene::from_json_str(r#"{
//!   "camera": {"eye": [0, 1, 4], "target": [0, 1, 0], "up": [0, 1, 0],
//!              "fov_y_deg": 60, "near": 0.1, "far": 100, "width": 64, "height": 48},
//!   "background": [0, 0, 0], "max_bounces": 2,
//!   "mirrors": [{"center": [0, 1, -2], "normal": [0, 0, 1], "up": [0, 1, 0],
//!                "half_size": [2, 1], "reflectance": [0.9, 0.9, 0.9]}] }"#, "doc.json")?;
//! let plan = scene.plan(&PlanOptions::default()).unwrap();
//! let options = DiagramOptions { mode: Mode::Plan, rays: 5, ..DiagramOptions::default() };
//! let diagram = Diagram::build(&scene, &plan, &options).unwrap();
//! // The eye at z = 4 mirrored in the wall at z = -2 sits at z = -8:
//! // ground (x, -z) = (0, 8) in the top view.
//! assert_eq!(diagram.passes[0].label, "E'");
//! assert_eq!(diagram.passes[0].ground, speculum_preview::glam::Vec2::new(0.0, 8.0));
//! let pixmap = diagram.draw().unwrap();
//! assert_eq!((pixmap.width(), pixmap.height()), (800, 600));
//! # Ok::<(), speculum_scene::SceneError>(())
//! ```
//!
//! ## Feature flags
//!
//! None.

pub use speculum_scene::glam;
pub use tiny_skia;
pub use tiny_skia::Pixmap;

mod canvas;
mod curved;
mod diagram;
mod draw;
mod error;
mod footprint;
mod label;
mod layers;
mod legend;
mod options;
mod output;
mod palette;
mod plot;
mod portal;
mod projection;
mod rays;
mod sheet;
mod text;
mod wedge;

pub use curved::{
    MAX_SPHERE_REFLECTIONS, SphereMirrorMark, SphereReflectionMark, WaterMark, reference_point,
};
pub use diagram::{Diagram, EyeMark, MirrorMark, MirroredScene, ObjectMark, PassMark, PrunedMark};
pub use error::DiagramError;
pub use footprint::Footprint;
pub use label::{
    eye_label, mirror_label, path_label, portal_label, roughness_label, surface_path_label,
};
pub use options::{DiagramOptions, MAX_RAYS, MAX_SIZE, MIN_SIZE, Mode, ViewRect};
pub use output::{encode_png, render_diagram, write_png};
pub use palette::{depth_color, mirror_color};
pub use plot::{LinePlot, Series};
pub use portal::PortalMark;
pub use projection::{PageTransform, ViewAxis};
pub use rays::SampleRay;
pub use wedge::Wedge;
