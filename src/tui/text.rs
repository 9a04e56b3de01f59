//! Text that fits: titles of parts dropped whole, words wrapped, and an ellipsis wherever
//! text must be cut.

/// Characters of `text` as the terminal counts them (the view's text is one cell a char).
pub fn width(text: &str) -> usize {
    text.chars().count()
}

/// `text` in at most `room` cells: whole, or cut at a word where one is near, with `…`.
pub fn ellipsize(text: &str, room: usize) -> String {
    if width(text) <= room {
        return text.to_string();
    }
    if room == 0 {
        return String::new();
    }
    let cut: String = text.chars().take(room - 1).collect();
    let at_word = cut.rfind(' ').filter(|&i| i >= cut.len() / 2).map_or(cut.as_str(), |i| &cut[..i]);
    format!("{}…", at_word.trim_end())
}

/// The parts joined by ` · `, as many as fit in order: the first always (cut with `…` if it
/// must be), the others whole or not at all.
pub fn fit_parts<S: AsRef<str>>(parts: &[S], room: usize) -> String {
    let mut out = String::new();
    for (i, part) in parts.iter().map(AsRef::as_ref).filter(|p| !p.is_empty()).enumerate() {
        if i == 0 {
            out = ellipsize(part, room);
        } else if width(&out) + 3 + width(part) <= room {
            out = format!("{out} · {part}");
        }
    }
    out
}

/// `text` wrapped at words into lines of at most `room` cells, at most `rows` lines; the last
/// ends with `…` when text is left over. A word longer than a line is cut with `…`.
pub fn wrap(text: &str, room: usize, rows: usize) -> Vec<String> {
    let mut lines: Vec<String> = Vec::new();
    let mut current = String::new();
    for word in text.split_whitespace() {
        if current.is_empty() {
            current = word.to_string();
        } else if width(&current) + 1 + width(word) <= room {
            current = format!("{current} {word}");
        } else {
            lines.push(std::mem::take(&mut current));
            current = word.to_string();
        }
    }
    if !current.is_empty() {
        lines.push(current);
    }
    if lines.len() > rows {
        let rest = lines[rows.saturating_sub(1)..].join(" ");
        lines.truncate(rows.saturating_sub(1));
        if rows > 0 {
            lines.push(format!("{}…", ellipsize(&rest, room.saturating_sub(1)).trim_end_matches('…')));
        }
    }
    lines.into_iter().map(|l| ellipsize(&l, room)).collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn parts_drop_whole_and_cuts_say_so() {
        let parts = ["Phase plane", "period 1", "stable"];
        assert_eq!(fit_parts(&parts, 40), "Phase plane · period 1 · stable");
        assert_eq!(fit_parts(&parts, 25), "Phase plane · period 1");
        assert_eq!(fit_parts(&parts, 8), "Phase…");
        assert_eq!(ellipsize("solver failed to converge", 12), "solver…");
    }

    #[test]
    fn wrapping_keeps_words_and_marks_what_is_left() {
        assert_eq!(
            wrap("solver failed to converge in 40 steps", 14, 5),
            ["solver failed", "to converge in", "40 steps"]
        );
        let two = wrap("solver failed to converge in 40 steps", 14, 2);
        assert_eq!(two.len(), 2);
        assert!(two[1].ends_with('…') && two[1].chars().count() <= 14, "{two:?}");
    }
}
