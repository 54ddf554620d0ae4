//! "Did you mean": the closest of a set of names to a mistyped one, by edit distance.

/// Edit (Levenshtein) distance between two names, in characters.
pub fn distance(a: &str, b: &str) -> usize {
    let b: Vec<char> = b.chars().collect();
    let mut row: Vec<usize> = (0..=b.len()).collect();
    for (i, ca) in a.chars().enumerate() {
        let mut prev = row[0];
        row[0] = i + 1;
        for (j, &cb) in b.iter().enumerate() {
            let cur = row[j + 1];
            row[j + 1] = (prev + usize::from(ca != cb)).min(row[j] + 1).min(cur + 1);
            prev = cur;
        }
    }
    row[b.len()]
}

/// The closest of `candidates` to `name`, if it is close enough to be a likely typo.
pub fn closest<'a>(name: &str, candidates: impl Iterator<Item = &'a str>) -> Option<&'a str> {
    candidates
        .map(|c| (distance(name, c), c))
        .filter(|(d, c)| *d <= (c.len().max(name.len()) / 3).max(2))
        .min_by_key(|(d, _)| *d)
        .map(|(_, c)| c)
}

/// `" (did you mean `X`?)"` for the closest candidate, or nothing when none is close.
pub fn did_you_mean<'a>(name: &str, candidates: impl Iterator<Item = &'a str>) -> String {
    closest(name, candidates)
        .map(|c| format!(" (did you mean `{c}`?)"))
        .unwrap_or_default()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn suggests_only_likely_typos() {
        assert_eq!(
            closest("sped", ["speed", "adc_speed", "time"].into_iter()),
            Some("speed")
        );
        assert_eq!(closest("zzzzzz", ["speed"].into_iter()), None);
        assert_eq!(distance("kitten", "sitting"), 3);
        assert_eq!(
            did_you_mean("yy", ["u", "y"].into_iter()),
            " (did you mean `y`?)"
        );
        assert_eq!(did_you_mean("zzzzzz", ["speed"].into_iter()), "");
    }
}
