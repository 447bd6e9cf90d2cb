//! Fitting a title or caption into the width it has: wrapped onto balanced lines, drawn
//! smaller, or shortened with "...", measured by the caller's font.

/// Smallest font size, in pixels, that a title or legend label is drawn at; below it,
/// text is shortened with "..." or left out.
pub const MIN_TEXT_PX: f32 = 7.0;

/// Fewest characters of a title kept before "..." when it is shortened.
const MIN_SHORTENED: usize = 4;

/// Text fitted into a width: the lines to draw and their font size in pixels.
#[derive(Clone, Debug, PartialEq)]
pub struct FittedText {
    /// Lines, top to bottom.
    pub lines: Vec<String>,
    /// Font size in pixels.
    pub size_px: f32,
}

impl FittedText {
    /// Height of the lines in pixels.
    pub fn height(&self) -> f32 {
        self.lines.len() as f32 * self.size_px * crate::render::text::LINE_HEIGHT
    }
}

/// Lays `text` out within `width` px: on one line at `size_px` if it fits; else broken
/// at spaces onto up to `max_lines` balanced lines (a break after ':' or before '(' is
/// preferred); else the same at smaller sizes, down to [`MIN_TEXT_PX`]; else shortened
/// with "..." on one line at that size. `None` when not even that fits.
pub fn fit_text(
    text: &str,
    size_px: f32,
    width: f32,
    max_lines: usize,
    measure: &mut dyn FnMut(&str, f32) -> f32,
) -> Option<FittedText> {
    let mut size = size_px;
    loop {
        if let Some(lines) = wrap(text, size, width, max_lines, measure) {
            return Some(FittedText {
                lines,
                size_px: size,
            });
        }
        if size <= MIN_TEXT_PX {
            break;
        }
        size = (size * 0.92).max(MIN_TEXT_PX);
    }
    // Shorten, character by character, keeping at least a few characters (a lone "..."
    // says nothing).
    let chars: Vec<char> = text.chars().collect();
    for n in (MIN_SHORTENED.min(chars.len())..chars.len()).rev() {
        let head: String = chars[..n].iter().collect();
        let cut = format!("{}...", head.trim_end().trim_end_matches([',', ':', ';']));
        if measure(&cut, size) <= width {
            return Some(FittedText {
                lines: vec![cut],
                size_px: size,
            });
        }
    }
    None
}

/// `text` on at most `max_lines` lines no wider than `width` at `size` px, or `None`.
fn wrap(
    text: &str,
    size: f32,
    width: f32,
    max_lines: usize,
    measure: &mut dyn FnMut(&str, f32) -> f32,
) -> Option<Vec<String>> {
    if measure(text, size) <= width {
        return Some(vec![text.to_string()]);
    }
    if max_lines < 2 {
        return None;
    }
    // Balanced two-way split first (the common case: "name: details"), then recurse.
    let spaces: Vec<usize> = text.match_indices(' ').map(|(i, _)| i).collect();
    let mut best: Option<(f32, Vec<String>)> = None;
    for &i in &spaces {
        let (a, b) = (text[..i].trim_end(), text[i + 1..].trim_start());
        if a.is_empty() || b.is_empty() {
            continue;
        }
        let wa = measure(a, size);
        if wa > width {
            continue;
        }
        let Some(rest) = wrap(b, size, width, max_lines - 1, measure) else {
            continue;
        };
        let widest = rest.iter().map(|l| measure(l, size)).fold(wa, f32::max);
        // Breaks between phrases cost less than their width suggests: after "name:", before
        // "(...)", after a comma.
        let weight = if a.ends_with(':') {
            0.6
        } else if b.starts_with('(') {
            0.7
        } else if a.ends_with(',') {
            0.85
        } else {
            1.0
        };
        let score = widest * weight;
        if best.as_ref().is_none_or(|(s, _)| score < *s) {
            let mut lines = vec![a.to_string()];
            lines.extend(rest);
            best = Some((score, lines));
        }
    }
    best.map(|(_, l)| l)
}
