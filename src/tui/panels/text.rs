//! Text helpers of the panels: word wrapping, and shortening at whole items.

/// Splits `text` into lines of at most `w` characters at spaces.
pub fn wrap(text: &str, w: usize) -> Vec<String> {
    let mut out = Vec::new();
    let mut line = String::new();
    for word in text.split_whitespace() {
        if !line.is_empty() && line.chars().count() + 1 + word.chars().count() > w {
            out.push(std::mem::take(&mut line));
        }
        if !line.is_empty() {
            line.push(' ');
        }
        line.push_str(word);
    }
    if !line.is_empty() {
        out.push(line);
    }
    out
}

/// The longest run of `text`'s first items (split at `sep`) that, with `mark` after it, fits
/// in `room` characters, joined by `sep` and followed by `mark`; `None` when not even the
/// first item fits. Never cuts inside an item.
pub fn whole_items(text: &str, sep: &str, room: usize, mark: &str) -> Option<String> {
    let mut out = String::new();
    for item in text.split(sep) {
        let next = if out.is_empty() {
            item.to_string()
        } else {
            format!("{out}{sep}{item}")
        };
        if next.chars().count() + mark.chars().count() > room {
            break;
        }
        out = next;
    }
    (!out.is_empty()).then(|| format!("{out}{mark}"))
}
