//! `speculum view --script FILE`: steps run one after another, each
//! through the same code as the keyboard, the mouse and the panels (the
//! steps are listed in `speculum view --help`, [`crate::view::HELP`]).

use std::path::{Path, PathBuf};

use crate::error::CliError;

/// One step.
#[derive(Debug, Clone, PartialEq)]
pub(crate) enum Step {
    Wait(u32),
    Time(u32),
    Key(String),
    Hold(String, u32),
    Drag {
        from: (f32, f32),
        to: (f32, f32),
        pan: bool,
    },
    Scroll(f32),
    Resize(u32, u32),
    Set(String, String),
    Screenshot(PathBuf),
    Capture(PathBuf),
    CaptureWindow(PathBuf),
    Replace {
        file: PathBuf,
        from: String,
        to: String,
    },
    ExpectError(String),
    ExpectOk,
    Quit,
}

/// A script: its steps with their line numbers.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct Script {
    pub(crate) name: String,
    pub(crate) steps: Vec<(usize, Step)>,
}

impl Script {
    /// Reads and parses the script at `path`.
    pub(crate) fn load(path: &Path) -> Result<Script, CliError> {
        let text = std::fs::read_to_string(path)
            .map_err(|e| CliError(format!("cannot read the script {}: {e}", path.display())))?;
        Script::parse(&text, &path.display().to_string())
    }

    /// Parses `text`; errors name `name` and the line.
    pub(crate) fn parse(text: &str, name: &str) -> Result<Script, CliError> {
        let mut steps = Vec::new();
        for (i, line) in text.lines().enumerate() {
            let at = i + 1;
            let fail = |why: String| CliError(format!("{name}:{at}: {why}"));
            let words = split(line).map_err(&fail)?;
            let Some((first, rest)) = words.split_first() else {
                continue;
            };
            let arity = |n: usize| {
                if rest.len() == n {
                    Ok(())
                } else {
                    Err(fail(format!(
                        "`{first}` takes {n} argument{}, got {}",
                        if n == 1 { "" } else { "s" },
                        rest.len()
                    )))
                }
            };
            let number = |s: &str| {
                s.parse::<f32>()
                    .ok()
                    .filter(|v| v.is_finite())
                    .ok_or_else(|| fail(format!("`{first}`: `{s}` is not a number")))
            };
            let count = |s: &str| {
                s.parse::<u32>()
                    .map_err(|_| fail(format!("`{first}`: `{s}` is not a whole number")))
            };
            let step = match first.as_str() {
                "wait" => {
                    arity(1)?;
                    Step::Wait(count(&rest[0])?)
                }
                "time" => {
                    arity(1)?;
                    let n = count(&rest[0])?;
                    if n == 0 {
                        return Err(fail("`time` needs at least 1 frame".into()));
                    }
                    Step::Time(n)
                }
                "key" => {
                    arity(1)?;
                    Step::Key(rest[0].clone())
                }
                "hold" => {
                    arity(2)?;
                    Step::Hold(rest[0].clone(), count(&rest[1])?)
                }
                "drag" => {
                    let pan = match rest.get(4).map(String::as_str) {
                        None => false,
                        Some("pan") if rest.len() == 5 => true,
                        Some(other) => {
                            return Err(fail(format!(
                                "`drag X0 Y0 X1 Y1 [pan]`: unexpected `{other}`"
                            )));
                        }
                    };
                    if rest.len() < 4 {
                        return Err(fail("`drag` takes X0 Y0 X1 Y1 [pan]".into()));
                    }
                    Step::Drag {
                        from: (number(&rest[0])?, number(&rest[1])?),
                        to: (number(&rest[2])?, number(&rest[3])?),
                        pan,
                    }
                }
                "scroll" => {
                    arity(1)?;
                    Step::Scroll(number(&rest[0])?)
                }
                "resize" => {
                    arity(2)?;
                    Step::Resize(count(&rest[0])?, count(&rest[1])?)
                }
                "set" => {
                    arity(2)?;
                    Step::Set(rest[0].clone(), rest[1].clone())
                }
                "screenshot" => {
                    arity(1)?;
                    Step::Screenshot(PathBuf::from(&rest[0]))
                }
                "capture" => {
                    arity(1)?;
                    Step::Capture(PathBuf::from(&rest[0]))
                }
                "capture-window" => {
                    arity(1)?;
                    Step::CaptureWindow(PathBuf::from(&rest[0]))
                }
                "replace" => {
                    arity(3)?;
                    Step::Replace {
                        file: PathBuf::from(&rest[0]),
                        from: rest[1].clone(),
                        to: rest[2].clone(),
                    }
                }
                "expect-error" => {
                    arity(1)?;
                    Step::ExpectError(rest[0].clone())
                }
                "expect-ok" => {
                    arity(0)?;
                    Step::ExpectOk
                }
                "quit" => {
                    arity(0)?;
                    Step::Quit
                }
                other => {
                    return Err(fail(format!(
                        "unknown step `{other}` (see `speculum view --help`)"
                    )));
                }
            };
            steps.push((at, step));
        }
        Ok(Script {
            name: name.to_owned(),
            steps,
        })
    }
}

/// The words of `line` up to a `#` outside quotes.
fn split(line: &str) -> Result<Vec<String>, String> {
    let mut words = Vec::new();
    let mut chars = line.chars().peekable();
    loop {
        while chars.peek().is_some_and(|c| c.is_whitespace()) {
            chars.next();
        }
        match chars.peek() {
            None | Some('#') => return Ok(words),
            Some('"') => {
                chars.next();
                let mut word = String::new();
                loop {
                    match chars.next() {
                        None => return Err("a quoted argument is not closed".into()),
                        Some('"') => break,
                        Some('\\') => match chars.next() {
                            Some(c @ ('"' | '\\')) => word.push(c),
                            Some('n') => word.push('\n'),
                            _ => return Err("only \\\", \\\\ and \\n may follow \\".into()),
                        },
                        Some(c) => word.push(c),
                    }
                }
                words.push(word);
            }
            Some(_) => {
                let mut word = String::new();
                while let Some(&c) = chars.peek() {
                    if c.is_whitespace() {
                        break;
                    }
                    word.push(c);
                    chars.next();
                }
                words.push(word);
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_step_parses() {
        let text = r#"
# a comment
wait 3
time 60
key F12
hold W 10
drag 10 20 110 20
drag 0 0 5 5 pan   # pan
scroll -2.5
resize 800 600
set technique texture
screenshot out/a.png
capture "with space.png"
capture-window all.png
replace scene.json "[1, 0, 0]" "[0, 1, \"x\"]"
expect-error "expected a number"
expect-ok
quit
"#;
        let s = Script::parse(text, "s.txt").unwrap();
        let steps: Vec<Step> = s.steps.iter().map(|(_, s)| s.clone()).collect();
        assert_eq!(
            steps,
            vec![
                Step::Wait(3),
                Step::Time(60),
                Step::Key("F12".into()),
                Step::Hold("W".into(), 10),
                Step::Drag {
                    from: (10.0, 20.0),
                    to: (110.0, 20.0),
                    pan: false
                },
                Step::Drag {
                    from: (0.0, 0.0),
                    to: (5.0, 5.0),
                    pan: true
                },
                Step::Scroll(-2.5),
                Step::Resize(800, 600),
                Step::Set("technique".into(), "texture".into()),
                Step::Screenshot("out/a.png".into()),
                Step::Capture("with space.png".into()),
                Step::CaptureWindow("all.png".into()),
                Step::Replace {
                    file: "scene.json".into(),
                    from: "[1, 0, 0]".into(),
                    to: "[0, 1, \"x\"]".into()
                },
                Step::ExpectError("expected a number".into()),
                Step::ExpectOk,
                Step::Quit,
            ]
        );
        assert_eq!(s.steps[0].0, 3);
        assert!(Script::parse("time 0", "s.txt").is_err());
    }

    #[test]
    fn errors_name_the_file_and_line() {
        let e = Script::parse("wait 1\nwiat 2\n", "s.txt").unwrap_err();
        assert_eq!(
            e.0,
            "s.txt:2: unknown step `wiat` (see `speculum view --help`)"
        );
        let e = Script::parse("wait x", "s.txt").unwrap_err();
        assert_eq!(e.0, "s.txt:1: `wait`: `x` is not a whole number");
        let e = Script::parse("key", "s.txt").unwrap_err();
        assert_eq!(e.0, "s.txt:1: `key` takes 1 argument, got 0");
        let e = Script::parse("capture \"open", "s.txt").unwrap_err();
        assert_eq!(e.0, "s.txt:1: a quoted argument is not closed");
        let e = Script::parse("drag 1 2 3 4 up", "s.txt").unwrap_err();
        assert!(e.0.contains("unexpected `up`"), "{}", e.0);
        let e = Script::parse("scroll inf", "s.txt").unwrap_err();
        assert!(e.0.contains("not a number"), "{}", e.0);
    }
}
