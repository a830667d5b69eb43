//! Every file in `tests/bad-scenes/` is run through `motes validate`: each must give its
//! expected message at a file:line:column, with exit code 2 for errors (0 for warnings), never
//! a panic, and within a time limit (a scene that asks for 10¹² particles or 10¹⁹ steps is
//! refused at load time, not attempted).

use std::path::PathBuf;
use std::process::Command;

fn bad_scenes_dir() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../tests/bad-scenes")
}

/// True if `text` holds `file:LINE:COL:` for some numbers.
fn has_location(text: &str, file: &str) -> bool {
    text.match_indices(file).any(|(i, _)| {
        let rest = &text[i + file.len()..];
        let mut parts = rest.splitn(4, ':');
        parts.next() == Some("")
            && parts.next().is_some_and(|l| !l.is_empty() && l.chars().all(|c| c.is_ascii_digit()))
            && parts.next().is_some_and(|c| !c.is_empty() && c.chars().all(|c| c.is_ascii_digit()))
    })
}

#[test]
fn issue_3_every_bad_scene_gets_a_clear_message_and_no_panic() {
    let mut files: Vec<PathBuf> = std::fs::read_dir(bad_scenes_dir())
        .expect("tests/bad-scenes exists")
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|x| x == "toml"))
        .collect();
    files.sort();
    assert!(files.len() >= 120, "at least 120 bad scenes, found {}", files.len());
    let mut failures = vec![];
    for f in &files {
        // Bytes, not a String: one case is not UTF-8 on purpose.
        let text = String::from_utf8_lossy(&std::fs::read(f).unwrap()).into_owned();
        let first = text.lines().next().unwrap_or("");
        let (warning, expected) = if let Some(e) = first.strip_prefix("# expect-warning:") {
            (true, e.trim())
        } else if let Some(e) = first.strip_prefix("# expect:") {
            (false, e.trim())
        } else {
            panic!("{} has no `# expect:` first line", f.display());
        };
        let t = std::time::Instant::now();
        let out = Command::new(env!("CARGO_BIN_EXE_motes")).arg("validate").arg(f).output().unwrap();
        let secs = t.elapsed().as_secs_f64();
        let stderr = String::from_utf8_lossy(&out.stderr);
        let name = f.display().to_string();
        let code = out.status.code();
        let mut problems = vec![];
        if secs > 20.0 {
            problems.push(format!("took {secs:.1} s (limit 20 s, a debug build)"));
        }
        if stderr.len() > 8192 {
            problems.push(format!("{} bytes of messages (a huge value echoed whole?)", stderr.len()));
        }
        if stderr.contains("panicked") {
            problems.push("panicked".to_string());
        }
        if code != Some(if warning { 0 } else { 2 }) {
            problems.push(format!("exit code {code:?}"));
        }
        if !stderr.contains(expected) {
            problems.push(format!("message lacks {expected:?}"));
        }
        if !has_location(&stderr, &name) {
            problems.push("no file:line:column".into());
        }
        if warning && !stderr.contains("warning") {
            problems.push("not reported as a warning".into());
        }
        if !problems.is_empty() {
            failures.push(format!("{}: {}\n{stderr}", f.display(), problems.join("; ")));
        }
    }
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}
