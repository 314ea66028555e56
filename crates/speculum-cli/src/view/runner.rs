//! The `--script` steps ([`crate::view::script`] parses them) run one a
//! frame (after rerun's `command_handling.rs`): what a step does through
//! the keyboard, the mouse or the window comes back as [`Command`]s for
//! the application to do by the same code as the user's input; `set`,
//! `replace` and the expectations act on the session here.
//!
//! ```text
//! each frame   waiting (wait N)? count down. A step in progress (hold, drag, replace,
//!              time)? its next stage. Otherwise the next step; none left: quit.
//! a failure    the step's error, which the application prefixes with FILE:LINE
//! ```

use std::path::PathBuf;
use std::time::{Duration, Instant};

use speculum::plan::Plan;
use speculum_wgpu::{Overlay, Technique};
use winit::event::MouseButton;
use winit::keyboard::KeyCode;

use crate::command_prelude::{check_output, check_overrides};
use crate::error::CliError;
use crate::view::input::ViewArea;
use crate::view::panels::PanelState;
use crate::view::scene_file;
use crate::view::script::{Script, Step};
use crate::view::session::Session;

/// How long `replace` waits for the reload.
const RELOAD_WAIT: Duration = Duration::from_secs(5);

/// What a step asks the application to do, as the user's input would.
#[derive(Debug, Clone, PartialEq)]
pub(crate) enum Command {
    /// A key pressed (`true`) or released.
    Key(KeyCode, bool),
    /// The pointer moved to a window pixel.
    Move((f32, f32)),
    Press(MouseButton),
    Release(MouseButton),
    /// Wheel notches over the view.
    Scroll(f32),
    /// Ask for a window of this inner size.
    Resize(u32, u32),
    /// F12's screenshot, to this path (a failure fails the step).
    Screenshot(PathBuf),
    /// Read back what the window shows at the end of this frame: the 3D
    /// view, or the whole window.
    Capture {
        path: PathBuf,
        whole: bool,
    },
    Quit,
}

/// What a step sees of the application besides the session.
pub(crate) struct Context<'a> {
    pub(crate) session: &'a mut Session,
    pub(crate) panels: &'a mut PanelState,
    /// The plan of the last frame drawn.
    pub(crate) plan: Option<&'a Plan>,
    /// The last frame's drawing error.
    pub(crate) draw_error: Option<&'a str>,
    /// Whether a reload is due (a watched file changed).
    pub(crate) reload_due: bool,
    pub(crate) view: ViewArea,
}

/// A script being run.
pub(crate) struct Runner {
    script: Script,
    next: usize,
    /// Frames to draw before the next step.
    wait: u32,
    pending: Option<Pending>,
}

/// A step that takes several frames.
enum Pending {
    Hold {
        key: KeyCode,
        frames: u32,
    },
    Drag {
        moved: bool,
        to: (f32, f32),
        button: MouseButton,
    },
    Reload {
        after: u64,
        deadline: Instant,
    },
    Time {
        left: u32,
        frames: u32,
        start: Instant,
    },
}

impl Runner {
    pub(crate) fn new(script: Script) -> Runner {
        Runner {
            script,
            next: 0,
            wait: 0,
            pending: None,
        }
    }

    /// `FILE:LINE` of the step run last.
    pub(crate) fn place(&self) -> String {
        let line = self
            .script
            .steps
            .get(self.next.saturating_sub(1))
            .map_or(0, |s| s.0);
        format!("{}:{line}", self.script.name)
    }

    /// This frame's part of the script: what the application is to do.
    pub(crate) fn step(&mut self, cx: Context<'_>) -> Result<Vec<Command>, CliError> {
        if self.wait > 0 {
            self.wait -= 1;
            return Ok(Vec::new());
        }
        if let Some(pending) = self.pending.take() {
            return self.go_on(pending, cx);
        }
        let Some((_, step)) = self.script.steps.get(self.next).cloned() else {
            return Ok(vec![Command::Quit]);
        };
        self.next += 1;
        let origin = cx.view.origin;
        let at = |p: (f32, f32)| (p.0 + origin.0, p.1 + origin.1);
        let key = |name: &str| key_code(name).ok_or_else(|| CliError(format!("no key `{name}`")));
        Ok(match step {
            Step::Wait(n) => {
                self.wait = n;
                vec![]
            }
            Step::Time(frames) => {
                self.pending = Some(Pending::Time {
                    left: frames,
                    frames,
                    start: Instant::now(),
                });
                vec![]
            }
            Step::Key(name) => {
                let key = key(&name)?;
                vec![Command::Key(key, true), Command::Key(key, false)]
            }
            Step::Hold(name, frames) => {
                let key = key(&name)?;
                self.pending = Some(Pending::Hold { key, frames });
                vec![Command::Key(key, true)]
            }
            Step::Drag { from, to, pan } => {
                if !cx.view.contains(at(from)) {
                    return Err(CliError(format!(
                        "drag from ({}, {}): outside the {} x {} view",
                        from.0, from.1, cx.view.size.0, cx.view.size.1
                    )));
                }
                let button = if pan {
                    MouseButton::Middle
                } else {
                    MouseButton::Left
                };
                self.pending = Some(Pending::Drag {
                    moved: false,
                    to: at(to),
                    button,
                });
                vec![Command::Move(at(from)), Command::Press(button)]
            }
            Step::Scroll(n) => vec![Command::Scroll(n)],
            Step::Resize(w, h) => vec![Command::Resize(w.max(1), h.max(1))],
            Step::Set(name, value) => {
                set(cx, &name, &value)?;
                vec![]
            }
            Step::Screenshot(path) => {
                check_output(&path)?;
                vec![Command::Screenshot(path)]
            }
            Step::Capture(path) => {
                check_output(&path)?;
                vec![Command::Capture { path, whole: false }]
            }
            Step::CaptureWindow(path) => {
                check_output(&path)?;
                vec![Command::Capture { path, whole: true }]
            }
            Step::Replace { file, from, to } => {
                let text = std::fs::read_to_string(&file)
                    .map_err(|e| CliError(format!("cannot read {}: {e}", file.display())))?;
                if !text.contains(&from) {
                    return Err(CliError(format!("{} has no `{from}`", file.display())));
                }
                let after = cx.session.reloads;
                scene_file::write_atomically(&file, text.replacen(&from, &to, 1).as_bytes())?;
                self.pending = Some(Pending::Reload {
                    after,
                    deadline: Instant::now() + RELOAD_WAIT,
                });
                vec![]
            }
            Step::ExpectError(text) => match &cx.session.error {
                Some(e) if e.contains(&text) => vec![],
                Some(e) => {
                    return Err(CliError(format!(
                        "expected an error with `{text}`, got: {e}"
                    )));
                }
                None => {
                    return Err(CliError(format!(
                        "expected an error with `{text}`, got none"
                    )));
                }
            },
            Step::ExpectOk => {
                if let Some(e) = cx.session.error.as_deref().or(cx.draw_error) {
                    return Err(CliError(format!("expected no error, got: {e}")));
                }
                vec![]
            }
            Step::Quit => vec![Command::Quit],
        })
    }

    /// The next stage of a step in progress.
    fn go_on(&mut self, pending: Pending, cx: Context<'_>) -> Result<Vec<Command>, CliError> {
        Ok(match pending {
            Pending::Hold { key, frames: 0 } => vec![Command::Key(key, false)],
            Pending::Hold { key, frames } => {
                self.pending = Some(Pending::Hold {
                    key,
                    frames: frames - 1,
                });
                vec![]
            }
            Pending::Drag {
                moved: false,
                to,
                button,
            } => {
                self.pending = Some(Pending::Drag {
                    moved: true,
                    to,
                    button,
                });
                vec![Command::Move(to)]
            }
            Pending::Drag { button, .. } => vec![Command::Release(button)],
            Pending::Time {
                left,
                frames,
                start,
            } => {
                if left > 1 {
                    self.pending = Some(Pending::Time {
                        left: left - 1,
                        frames,
                        start,
                    });
                } else {
                    let seconds = start.elapsed().as_secs_f64();
                    let ms = seconds * 1e3 / f64::from(frames);
                    println!(
                        "{frames} frames in {seconds:.3} s: {ms:.2} ms a frame ({:.1} fps), \
                         {} x {}, {}",
                        1e3 / ms,
                        cx.session.size.0,
                        cx.session.size.1,
                        cx.session.settings.technique.name()
                    );
                }
                vec![]
            }
            Pending::Reload { after, deadline } => {
                if cx.session.reloads <= after || cx.reload_due {
                    if Instant::now() > deadline {
                        return Err(CliError(format!(
                            "the scene was not reloaded within {} s",
                            RELOAD_WAIT.as_secs()
                        )));
                    }
                    self.pending = Some(Pending::Reload { after, deadline });
                }
                vec![]
            }
        })
    }
}

/// A key of the script by its name (as winit names key codes, without
/// `Key`: `F12`, `R`, `Tab`, `W`).
fn key_code(name: &str) -> Option<KeyCode> {
    Some(match name.to_ascii_uppercase().as_str() {
        "F1" => KeyCode::F1,
        "F12" => KeyCode::F12,
        "TAB" => KeyCode::Tab,
        "R" => KeyCode::KeyR,
        "O" => KeyCode::KeyO,
        "W" => KeyCode::KeyW,
        "A" => KeyCode::KeyA,
        "S" => KeyCode::KeyS,
        "D" => KeyCode::KeyD,
        "Q" => KeyCode::KeyQ,
        "E" => KeyCode::KeyE,
        "ESCAPE" => KeyCode::Escape,
        _ => return None,
    })
}

/// `set NAME VALUE`: the options of the panels.
fn set(cx: Context<'_>, name: &str, value: &str) -> Result<(), CliError> {
    let s = &mut cx.session.settings;
    let bad = || CliError(format!("set {name}: bad value `{value}`"));
    let on_off = |v: &str| match v {
        "on" => Ok(true),
        "off" => Ok(false),
        _ => Err(bad()),
    };
    match name {
        "technique" => {
            s.technique = value
                .parse::<Technique>()
                .map_err(|e| CliError(format!("set {name}: {e}")))?;
        }
        "max-bounces" => {
            let n: u32 = value.parse().map_err(|_| bad())?;
            check_overrides(Some(n), [None, None])?;
            s.max_bounces = Some(n);
        }
        "msaa" => {
            s.msaa = match value {
                "1" => 1,
                "4" => 4,
                _ => return Err(bad()),
            }
        }
        "overlay" => {
            s.overlay = Overlay::None;
            cx.panels.isolated = None;
            match value {
                "none" => {}
                "depth" => s.overlay = Overlay::Depth,
                _ => {
                    let id: usize = value
                        .strip_prefix("isolate:")
                        .and_then(|v| v.parse().ok())
                        .ok_or_else(bad)?;
                    let path = cx
                        .plan
                        .and_then(|p| p.passes().get(id))
                        .map(|p| p.path.clone())
                        .ok_or_else(|| CliError(format!("set overlay: no pass {id}")))?;
                    cx.panels.isolated = Some(path);
                }
            }
        }
        "controller" => {
            if value != "orbit" && value != "fly" {
                return Err(bad());
            }
            if value != cx.session.controller.name() {
                cx.session.controller = cx.session.controller.switched();
            }
        }
        "cull" => s.cull = on_off(value)?,
        "scissor" => s.scissor = on_off(value)?,
        "outlines" => s.outlines = on_off(value)?,
        "clip" => {
            s.clip = match value {
                "oblique" => speculum_wgpu::ClipMethod::ObliqueNearPlane,
                "clip-distances" => speculum_wgpu::ClipMethod::ClipDistances,
                _ => return Err(bad()),
            }
        }
        _ if name.starts_with("roughness:") => {
            let index: usize = name["roughness:".len()..]
                .parse()
                .map_err(|_| CliError(format!("set {name}: bad mirror index")))?;
            let roughness: f32 = value.parse().map_err(|_| bad())?;
            cx.session
                .set_roughness(index, roughness)
                .map_err(|e| CliError(format!("set {name}: {e}")))?;
        }
        _ => return Err(CliError(format!("set: no option `{name}`"))),
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_key_the_help_names_is_known() {
        for name in ["F12", "R", "Tab", "O", "F1", "W", "A", "S", "D", "Q", "E"] {
            assert!(key_code(name).is_some(), "{name}");
        }
        assert_eq!(key_code("tab"), Some(KeyCode::Tab));
        assert_eq!(key_code("F13"), None);
    }
}
