//! The fuzzer's edits: a seeded portable generator and structure-aware mutations of a seed
//! file (tokens deleted, duplicated, swapped or cut; special numbers; long names and strings;
//! deep nesting; bytes that are not UTF-8; tokens spliced from another seed).

/// SplitMix64: a small, portable, seeded generator (the fuzzer's only source of choices).
pub(super) struct Rng(u64);

impl Rng {
    /// The generator of input `index` under `seed`.
    pub(super) fn new(seed: u64, index: u64) -> Self {
        let mut r = Rng(seed ^ index.wrapping_mul(0x9E37_79B9_7F4A_7C15));
        r.next();
        r
    }

    pub(super) fn next(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }

    /// A number in `0..n` (`n` > 0).
    pub(super) fn below(&mut self, n: usize) -> usize {
        (self.next() % n as u64) as usize
    }

    pub(super) fn pick<'a, T>(&mut self, items: &'a [T]) -> &'a T {
        &items[self.below(items.len())]
    }
}

/// Numbers that probe the edges of every range check and of the number parser.
const SPECIAL_NUMBERS: &[&str] = &[
    "NaN",
    "inf",
    "-inf",
    "-0",
    "-0.0",
    "0",
    "0.0",
    "-1",
    "-1.0",
    "1e308",
    "1.7976931348623157e308",
    "-1e308",
    "5e-324",
    "2.2250738585072014e-308",
    "9007199254740992",
    "9007199254740993",
    "4294967295",
    "4294967296",
    "18446744073709551615",
    "18446744073709551616",
    "340282366920938463463374607431768211456",
    "99999999999999999999999999999999999999999999",
    "1e99999",
    "-1e99999",
    "1e-99999",
    "0x10",
    "1_000",
    "1.",
    ".5",
    "1e",
    "+1",
    "--1",
];

/// Punctuation and fragments that break the syntax.
const FRAGMENTS: &[&str] = &[
    ",", ":", "(", ")", "[", "]", "{", "}", "\"", "//", "/*", "'", "#", "r#\"", "Some(", "None",
    "true", "()", ",,",
];

/// Byte sequences that are not UTF-8: a lone continuation byte, an overlong encoding, a
/// surrogate, a byte that never occurs, and a sequence cut short.
const NOT_UTF8: &[&[u8]] = &[
    b"\x80",
    b"\xC0\x80",
    b"\xED\xA0\x80",
    b"\xFF",
    b"\xE2\x82",
    b"\xF4\x90\x80\x80",
];

/// The tokens of a seed: comments, strings, words and numbers, whitespace, single characters.
fn tokenize(text: &str) -> Vec<&str> {
    let mut out = Vec::new();
    let mut rest = text;
    while !rest.is_empty() {
        let n = token_len(rest);
        out.push(&rest[..n]);
        rest = &rest[n..];
    }
    out
}

/// The byte length of the token `s` starts with.
fn token_len(s: &str) -> usize {
    if let Some(body) = s.strip_prefix("//") {
        return 2 + body.find('\n').unwrap_or(body.len());
    }
    if let Some(body) = s.strip_prefix('"') {
        let mut escaped = false;
        for (i, c) in body.char_indices() {
            match c {
                '\\' if !escaped => escaped = true,
                '"' if !escaped => return i + 2,
                _ => escaped = false,
            }
        }
        return s.len();
    }
    let class = |c: char| -> u8 {
        if c.is_whitespace() {
            0
        } else if c.is_alphanumeric() || matches!(c, '_' | '.' | '+' | '-') {
            1
        } else {
            2
        }
    };
    let first = s.chars().next().map_or(2, class);
    if first == 2 {
        return s.chars().next().map_or(1, char::len_utf8);
    }
    s.find(|c| class(c) != first).unwrap_or(s.len())
}

/// Whether a token is significant (not whitespace or a comment).
fn significant(t: &[u8]) -> bool {
    !t.is_empty() && !t[0].is_ascii_whitespace() && !t.starts_with(b"//")
}

/// One input: `seed` changed by one to four edits.
pub(super) fn mutate(rng: &mut Rng, seed: &str, seeds: &[String]) -> Vec<u8> {
    let mut tokens: Vec<Vec<u8>> = tokenize(seed)
        .iter()
        .map(|t| t.as_bytes().to_vec())
        .collect();
    for _ in 0..=rng.below(4) {
        edit(rng, &mut tokens, seeds);
    }
    tokens.concat()
}

/// The index of a significant token (or 0 when there is none).
fn any_token(rng: &mut Rng, tokens: &[Vec<u8>]) -> usize {
    for _ in 0..16 {
        let k = rng.below(tokens.len().max(1));
        if tokens.get(k).is_some_and(|t| significant(t)) {
            return k;
        }
    }
    0
}

/// The index of a number token, if one is found quickly.
fn number_token(rng: &mut Rng, tokens: &[Vec<u8>]) -> Option<usize> {
    (0..32).map(|_| rng.below(tokens.len().max(1))).find(|&k| {
        tokens
            .get(k)
            .and_then(|t| t.first())
            .is_some_and(|b| b.is_ascii_digit() || *b == b'-')
    })
}

/// One structure-aware edit.
fn edit(rng: &mut Rng, tokens: &mut Vec<Vec<u8>>, seeds: &[String]) {
    if tokens.is_empty() {
        tokens.push(rng.pick(FRAGMENTS).as_bytes().to_vec());
        return;
    }
    let k = any_token(rng, tokens);
    match rng.below(12) {
        0 => {
            tokens.remove(k);
        }
        1 => tokens.insert(k, tokens[k].clone()),
        2 => {
            let j = any_token(rng, tokens);
            tokens.swap(k, j);
        }
        3 | 4 => {
            let at = number_token(rng, tokens).unwrap_or(k);
            tokens[at] = rng.pick(SPECIAL_NUMBERS).as_bytes().to_vec();
        }
        5 => tokens.insert(k, rng.pick(FRAGMENTS).as_bytes().to_vec()),
        6 => tokens[k] = long_name(rng),
        7 => nest(rng, tokens, k),
        8 => not_utf8(rng, tokens, k),
        9 => tokens.truncate(k),
        10 => {
            let seed: &String = rng.pick(seeds);
            let other = tokenize(seed);
            let t = other[any_significant(rng, &other)];
            tokens[k] = t.as_bytes().to_vec();
        }
        _ => tokens[k] = long_string(rng),
    }
}

/// The index of a significant token of `tokens` (strings).
fn any_significant(rng: &mut Rng, tokens: &[&str]) -> usize {
    (0..16)
        .map(|_| rng.below(tokens.len().max(1)))
        .find(|&k| tokens.get(k).is_some_and(|t| significant(t.as_bytes())))
        .unwrap_or(0)
}

/// A name just past the echo limit, a long one, or (rarely) one of a megabyte.
fn long_name(rng: &mut Rng) -> Vec<u8> {
    let len = *rng.pick(&[1, 64, 65, 1000, 1000, 1000, 1000, 1 << 20]);
    let mut name = vec![b'x'; len];
    name[0] = b'z';
    name
}

/// A string that is long, empty, unclosed, or full of escapes.
fn long_string(rng: &mut Rng) -> Vec<u8> {
    match rng.below(4) {
        0 => b"\"\"".to_vec(),
        1 => b"\"unclosed".to_vec(),
        2 => b"\"\\u{110000}\\x\"".to_vec(),
        _ => {
            let mut s = vec![b'"'];
            s.extend(std::iter::repeat_n(b'y', 5000));
            s.push(b'"');
            s
        }
    }
}

/// Token `k` inside `depth` brackets of one kind.
fn nest(rng: &mut Rng, tokens: &mut [Vec<u8>], k: usize) {
    let depth = *rng.pick(&[2, 8, 63, 64, 65, 129, 1000, 20_000]);
    let (open, close) = *rng.pick(&[(b'(', b')'), (b'[', b']'), (b'{', b'}')]);
    let mut t = vec![open; depth];
    t.extend_from_slice(&tokens[k]);
    t.extend(std::iter::repeat_n(close, depth));
    tokens[k] = t;
}

/// Bytes that are not UTF-8, before, inside or instead of token `k`.
fn not_utf8(rng: &mut Rng, tokens: &mut [Vec<u8>], k: usize) {
    let bad = rng.pick(NOT_UTF8).to_vec();
    let t = &mut tokens[k];
    let at = rng.below(t.len() + 1);
    // Inside a multi-byte character is as good a place as any: it is what a broken file holds.
    t.splice(at..at, bad);
}
