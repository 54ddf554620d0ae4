//! Messages about files a user wrote, shared by every module that checks one (scenario files,
//! parameter files): "did you mean" (the closest of a list of names to a misspelt one) and
//! the line and column of a byte offset.

/// Line and column (1-based) of byte offset `at` in `text`.
pub fn line_column(text: &str, at: usize) -> (usize, usize) {
    let before = &text[..at.min(text.len())];
    let line = before.matches('\n').count() + 1;
    let column = before.rsplit('\n').next().map_or(0, |l| l.chars().count()) + 1;
    (line, column)
}

/// The closest of a list of names to a misspelt one (the identification library's, so that
/// every message in the project suggests the same way).
pub use airmotor_sysid::util::names::closest;
