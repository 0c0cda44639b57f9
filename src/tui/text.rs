//! Text that fits: lines broken at spaces, titles shortened by leaving out whole pieces, so no
//! message or title is ever cut in the middle of a word; and the dashboard's words for a
//! library error.

use ratatui::text::{Line, Span};

/// A library error as the dashboard shows it: the one place its refusals are worded, so the
/// library's hints can be said in the dashboard's own terms (its rows and keys).
pub fn error_text(e: &crate::Error) -> String {
    super::hints::error_text(e)
}

/// `text` broken at spaces into rows at most `width` columns wide; later rows are indented
/// by `indent` spaces. Only a single word longer than a row is broken.
pub fn wrap(text: &str, width: usize, indent: usize) -> Vec<String> {
    let width = width.max(indent + 1);
    let mut rows: Vec<String> = Vec::new();
    let mut row = String::new();
    let mut row_len = 0;
    let mut has_word = false;
    for word in text.split_whitespace() {
        let mut word: Vec<char> = word.chars().collect();
        loop {
            if !has_word {
                let lead = if rows.is_empty() { 0 } else { indent };
                row = " ".repeat(lead);
                row_len = lead;
            }
            let sep = usize::from(has_word);
            if row_len + sep + word.len() <= width {
                if has_word {
                    row.push(' ');
                }
                row.extend(&word);
                row_len += sep + word.len();
                has_word = true;
                break;
            }
            if has_word {
                rows.push(std::mem::take(&mut row));
                has_word = false;
                continue;
            }
            // a word longer than a whole row: the only place a word is broken
            let room = width - row_len;
            row.extend(&word[..room]);
            rows.push(std::mem::take(&mut row));
            word = word[room..].to_vec();
        }
    }
    if has_word || rows.is_empty() {
        rows.push(row);
    }
    rows
}

/// A title made of pieces, each `(spans, rank)`: while it is wider than `width`, the piece of
/// the highest rank is left out whole (rank 0 stays); if the pieces of rank 0 are still too
/// wide, their words are cut at the last space that fits, with `…`.
pub fn fit_title(pieces: Vec<(Vec<Span<'static>>, u8)>, width: usize) -> Line<'static> {
    let mut pieces = pieces;
    let total = |p: &[(Vec<Span>, u8)]| -> usize {
        p.iter().flat_map(|(s, _)| s.iter()).map(Span::width).sum()
    };
    while total(&pieces) > width {
        let Some((i, _)) = pieces
            .iter()
            .enumerate()
            .filter(|(_, (_, r))| *r > 0)
            .max_by_key(|(i, (_, r))| (*r, *i))
        else {
            break;
        };
        pieces.remove(i);
    }
    let spans: Vec<Span> = pieces.into_iter().flat_map(|(s, _)| s).collect();
    let line = Line::from(spans);
    if line.width() <= width {
        return line;
    }
    shorten(line, width)
}

/// `line` shortened to `width` columns at a space, ending in `…`.
fn shorten(line: Line<'static>, width: usize) -> Line<'static> {
    let mut out: Vec<Span<'static>> = Vec::new();
    let mut used = 0;
    let room = width.saturating_sub(1);
    for span in line.spans {
        let w = span.width();
        if used + w <= room {
            used += w;
            out.push(span);
            continue;
        }
        let text: String = span.content.chars().take(room - used).collect();
        let cut = match text.rfind(' ') {
            Some(i) => text[..i].to_string(),
            None if used > 0 => String::new(),
            None => text,
        };
        out.push(Span::styled(cut, span.style));
        break;
    }
    out.push(Span::raw("…"));
    Line::from(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn wrapping_breaks_at_spaces_only() {
        let rows = wrap("invalid omega = 0: must be a finite number > 0", 20, 2);
        assert_eq!(
            rows,
            vec!["invalid omega = 0:", "  must be a finite", "  number > 0"]
        );
        for r in &rows {
            assert!(r.chars().count() <= 20);
        }
        // a word longer than a row is the only one broken
        let rows = wrap("see /a/very/long/path/name here", 10, 0);
        assert_eq!(rows, vec!["see", "/a/very/lo", "ng/path/na", "me here"]);
        assert_eq!(wrap("", 10, 0), vec![String::new()]);
    }

    #[test]
    fn titles_leave_out_whole_pieces_by_rank() {
        let piece = |t: &'static str, r| (vec![Span::raw(t)], r);
        let pieces = || {
            vec![
                piece("Map RMS u1'", 0),
                piece(" over (Omega, phi)", 2),
                piece(" · 12/768", 1),
            ]
        };
        assert_eq!(
            fit_title(pieces(), 80).to_string(),
            "Map RMS u1' over (Omega, phi) · 12/768"
        );
        assert_eq!(fit_title(pieces(), 25).to_string(), "Map RMS u1' · 12/768");
        assert_eq!(fit_title(pieces(), 12).to_string(), "Map RMS u1'");
        assert_eq!(fit_title(pieces(), 9).to_string(), "Map RMS…");
    }
}
