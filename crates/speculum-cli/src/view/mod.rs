//! `speculum view`: the scene live in a window (winit, a wgpu surface,
//! egui panels), drawn every frame by [`speculum_wgpu::Renderer::draw`],
//! with its plan, a bird's-eye inset, debug overlays, hot reload and a
//! scripted mode.
//!
//! ```text
//! mod.rs            the command's arguments, the checks before a window opens
//! camera_control    orbit and fly cameras as math (no window)
//! scene_file        the scene file's camera block: as text, and written back in place
//! script            the --script steps, parsed
//! watch             the scene file and what it names, watched (notify)
//! session           what the viewer shows: scene, options, camera, plan, errors
//! panels            the egui panels, the plan tree, the legend; the 3D view's place
//! input             pointer and keys as camera moves and actions
//! runner            the --script steps run, one a frame, as commands
//! surface           the window's wgpu surface: configure, resize, acquire
//! painter           egui's context, textures and paint into the surface
//! viewport          the 3D view: the scene prepared and drawn into its texture
//! capture           F12 screenshots (render's path) and read back of the window
//! inset             the bird's-eye diagram as an egui texture
//! app               the winit application: state, event handler, the frame's steps
//! ```
//!
//! Imports point down this list's dependencies: `app` uses every other
//! module; none of them uses `app`.

mod app;
mod camera_control;
mod capture;
mod input;
mod inset;
mod painter;
mod panels;
mod runner;
mod scene_file;
mod script;
mod session;
mod surface;
mod viewport;
mod watch;

use std::path::PathBuf;

use clap::Args;

use crate::command_prelude::{BackendArg, TechniqueArg, check_msaa, check_overrides, parse_ipd};
use crate::error::CliError;

/// `speculum view --help` after the options: keys, mouse, script steps.
pub(crate) const HELP: &str = "\
Examples:
  speculum view
  speculum view scenes/corridor.json --size 1280 720 --technique texture
  speculum view scenes/house.json --script steps.txt

Mouse and keys (over the 3D view):
  orbit camera   drag: rotate about the target (0.01 rad per pixel), wheel: zoom (x0.9 a
                 notch), shift-drag or middle-drag: pan
  fly camera     W A S D: forward, left, back, right; Q E: down, up; drag: look
  Tab            switch between orbit and fly      R    back to the scene's camera
  O              the reflection-depth overlay       F1   show or hide the panels
  F12            screenshot-NNN.png into --screenshot-dir: the 3D view as `speculum render`
                 writes it for the same scene, camera, options and the view's current size
The panels: technique, clip, max bounces, MSAA, culling, scissor, curved method, shading;
the camera block (copy, or write into the scene file); the depth overlay with its legend,
scissor outlines, the plan as a tree (click a pass to isolate it); each mirror's roughness
(a slider: the scene as drawn, until the file reloads); frame and GPU times;
the bird's-eye diagram. An edit of the scene file (or a mesh or texture it names) reloads
it; an edit that does not load shows its error and the last good scene stays.
The 3D view fills the window left of the panels (360 points wide to start with; drag
their edge to resize them, F1 hides them) and follows the window's size.

Script steps (--script FILE), one per line; `#` starts a comment; arguments
with spaces in double quotes (\\\" and \\\\ inside). Pixels are the 3D view's,
(0, 0) its top-left corner:
  wait N                  draw N frames
  time N                  draw N frames and print on stdout how long they took
  key NAME                press and release a key (F12, R, Tab, O, F1)
  hold NAME N             hold a key for N frames (W, A, S, D, Q, E fly)
  drag X0 Y0 X1 Y1 [pan]  drag with the left button (orbit / look), or pan
  scroll N                N wheel notches (positive: closer)
  resize W H              ask for a W x H window (the 3D view takes what the panels leave)
  set NAME VALUE          technique stencil|texture|background|clip-planes|stencil-first,
                          max-bounces N, msaa 1|4, overlay none|depth|isolate:ID,
                          controller orbit|fly, cull on|off, scissor on|off,
                          clip oblique|clip-distances, outlines on|off,
                          roughness:I R (mirrors[I].roughness, 0 to 1, until a reload)
  screenshot PATH         as F12, to PATH
  capture PATH            the 3D view as the window shows it, read back from the window
  capture-window PATH     the whole window, panels included
  replace FILE FROM TO    replace the first FROM in FILE by TO (atomically), then wait
                          (at most 5 s) until the viewer has reloaded the scene
  expect-error TEXT       fail unless the viewer shows an error containing TEXT
  expect-ok               fail if the viewer shows an error
  quit                    close the window (exit status 0)
A step that fails stops the script with its line, and `speculum view` exits 1.";

/// Arguments of `speculum view`.
#[derive(Args)]
pub(crate) struct ViewArgs {
    /// Scene file (JSON); the built-in demo scene without one. Watched: an
    /// edit of it, or of a mesh or texture it names, reloads it.
    pub(crate) scene: Option<PathBuf>,
    /// How mirrors are drawn (also in the panel).
    #[arg(long, value_enum, default_value = "stencil")]
    pub(crate) technique: TechniqueArg,
    /// GPU API (WGPU_BACKEND also selects it).
    #[arg(long, value_enum, default_value = "auto")]
    pub(crate) backend: BackendArg,
    /// Samples per pixel: 1 or 4.
    #[arg(long, default_value_t = 1)]
    pub(crate) msaa: u32,
    /// Override the scene's max_bounces.
    #[arg(long)]
    pub(crate) max_bounces: Option<u32>,
    /// The 3D view's starting size in pixels (as `render --width W
    /// --height H`; the window opens to hold it beside the panels, and the
    /// view then follows the window); the scene camera's without it.
    #[arg(long, num_args = 2, value_names = ["W", "H"])]
    pub(crate) size: Option<Vec<u32>>,
    /// Draw as fast as possible instead of at the display's refresh rate.
    #[arg(long)]
    pub(crate) no_vsync: bool,
    /// Where F12 and the screenshot button write `screenshot-NNN.png`.
    #[arg(long, default_value = ".")]
    pub(crate) screenshot_dir: PathBuf,
    /// Run the steps of FILE (see below), then exit; exits with an error
    /// when a step fails.
    #[arg(long, value_name = "FILE")]
    pub(crate) script: Option<PathBuf>,
    /// Show a headset's two eyes, IPD metres apart, side by side (each
    /// half of the view one eye, as `render --stereo IPD`); the panels show
    /// the left eye's plan.
    #[arg(long, value_name = "IPD", allow_negative_numbers = true, value_parser = parse_ipd)]
    pub(crate) stereo: Option<f32>,
}

pub(crate) fn run(args: &ViewArgs, quiet: bool) -> Result<(), CliError> {
    check_msaa(args.msaa)?;
    let size = match args.size.as_deref() {
        None => None,
        Some([w, h]) => {
            check_overrides(None, [Some(*w), Some(*h)]).map_err(|e| {
                CliError(
                    e.0.replace("--width", "--size W")
                        .replace("--height", "--size H"),
                )
            })?;
            Some((*w, *h))
        }
        Some(_) => return Err(CliError("--size takes a width and a height".into())),
    };
    check_overrides(args.max_bounces, [None, None])?;
    if !args.screenshot_dir.is_dir() {
        return Err(CliError(format!(
            "--screenshot-dir {}: no such folder",
            args.screenshot_dir.display()
        )));
    }
    let script = match &args.script {
        Some(path) => Some(script::Script::load(path)?),
        None => None,
    };
    let start = session::Start {
        technique: args.technique.to_technique(),
        max_bounces: args.max_bounces,
        msaa: args.msaa,
        stereo: args.stereo,
    };
    // Before the display: a scene that cannot be shown is refused the
    // same way with or without a window.
    let session = session::Session::open(args.scene.as_ref(), size, start)?;
    let display = ["DISPLAY", "WAYLAND_DISPLAY"]
        .iter()
        .any(|v| std::env::var_os(v).is_some_and(|v| !v.is_empty()));
    if !display {
        return Err(CliError(format!(
            "no display: `speculum view` needs a window ({}); `speculum render` and \
             `speculum trace` work without one",
            "set DISPLAY for X11 or WAYLAND_DISPLAY for Wayland"
        )));
    }
    let backend = args.backend.to_backend()?;
    let options = app::WindowOptions {
        backend,
        vsync: !args.no_vsync,
        screenshot_dir: args.screenshot_dir.clone(),
        quiet,
    };
    app::run(session, script, options)
}

#[cfg(test)]
mod tests {
    /// The help's `set technique` line is the technique list itself
    /// (`Technique::ALL`), so the two cannot drift apart.
    #[test]
    fn the_help_names_every_technique_in_order() {
        let names: Vec<&str> = speculum_wgpu::Technique::ALL
            .iter()
            .map(|t| t.name())
            .collect();
        let line = format!("technique {},", names.join("|"));
        assert!(super::HELP.contains(&line), "{line}");
    }
}
