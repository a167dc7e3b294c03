//! Mutations of valid input files: byte flips, truncation, duplicated and deleted lines
//! (elements, tables), swapped lines and words (keys), extreme and non-finite numbers, huge
//! repeat counts, invalid UTF-8. Positions are fractions of the text, so one mutation applies
//! to any seed.

use proptest::prelude::*;

/// Numbers a hostile or careless file might hold.
const EXTREMES: &[&str] = &[
    "NaN",
    "nan",
    "inf",
    "-inf",
    "1e308",
    "-1e308",
    "1e309",
    "0",
    "-0",
    "-1",
    "1e-320",
    "4.9e-324",
    "1e9",
    "1e-9",
    "99999999999999999999",
    "18446744073709551616",
    "-2147483649",
    "0x10",
    "1_000",
    "",
    "1e",
    ".",
    "+",
    "1e6",
    "1e-6",
    "3.4028235e38",
];

/// Text a file might have pasted into it.
const SNIPPETS: &[&str] = &[
    "<",
    ">",
    "\"",
    "'",
    "=",
    "[",
    "]",
    "[[",
    "]]",
    "{",
    "}",
    "\n",
    "#",
    "<!--",
    "-->",
    "<robot>",
    "</robot>",
    "<link name=\"x\"/>",
    "<rail:suspension/>",
    "[flexible]",
    "[[segment]]",
    "[turnout]",
    "[irregularities]",
    "[output]",
    "[[case]]",
    "point.begin",
    "point.end",
    "\u{0}",
    "\u{feff}",
    "é",
    "\r",
    "\t",
    "&amp;",
    "&bogus;",
    "<![CDATA[",
];

/// The largest mutated file \[bytes\]: just over the readers' limit of 64 MiB, so that the
/// limit is hit, without repeats compounding into gigabytes.
const CAP_BYTES: usize = (64 << 20) + (1 << 20);

/// One mutation.
#[derive(Clone, Debug)]
pub enum Mutation {
    /// XOR one byte.
    Flip { at: f64, xor: u8 },
    /// Cut the text.
    Truncate { at: f64 },
    /// Repeat a run of lines (an element, a table) `times` over.
    Duplicate { at: f64, lines: usize, times: usize },
    /// Delete a run of lines.
    Delete { at: f64, lines: usize },
    /// Swap two lines.
    SwapLines { a: f64, b: f64 },
    /// Swap two words (keys, attribute names).
    SwapWords { a: f64, b: f64 },
    /// Replace the n-th number by an extreme one.
    Extreme { nth: usize, value: usize },
    /// Insert bytes that are not UTF-8.
    InvalidUtf8 { at: f64 },
    /// Insert a snippet.
    Insert { at: f64, snippet: usize },
}

/// Any mutation; repeat counts up to 20 000 ("huge"), most small.
pub fn mutation() -> impl Strategy<Value = Mutation> {
    let f = 0.0..1.0f64;
    prop_oneof![
        (f.clone(), 1..=255u8).prop_map(|(at, xor)| Mutation::Flip { at, xor }),
        f.clone().prop_map(|at| Mutation::Truncate { at }),
        (f.clone(), 1..8usize, prop_oneof![1..4usize, 4..20_000usize])
            .prop_map(|(at, lines, times)| Mutation::Duplicate { at, lines, times }),
        (f.clone(), 1..8usize).prop_map(|(at, lines)| Mutation::Delete { at, lines }),
        (f.clone(), f.clone()).prop_map(|(a, b)| Mutation::SwapLines { a, b }),
        (f.clone(), f.clone()).prop_map(|(a, b)| Mutation::SwapWords { a, b }),
        (0..200usize, 0..EXTREMES.len()).prop_map(|(nth, value)| Mutation::Extreme { nth, value }),
        (0..200usize, 0..EXTREMES.len()).prop_map(|(nth, value)| Mutation::Extreme { nth, value }),
        f.clone().prop_map(|at| Mutation::InvalidUtf8 { at }),
        (f, 0..SNIPPETS.len()).prop_map(|(at, snippet)| Mutation::Insert { at, snippet }),
    ]
}

/// A seed (index into the seeds) and 1–5 mutations.
pub fn case(seeds: usize) -> impl Strategy<Value = (usize, Vec<Mutation>)> {
    (0..seeds, proptest::collection::vec(mutation(), 1..=5))
}

/// A position in 0 ..= len (a byte offset).
fn index(at: f64, len: usize) -> usize {
    ((at * len as f64) as usize).min(len)
}

/// One of `n` ≥ 1 items.
fn pick(at: f64, n: usize) -> usize {
    ((at * n as f64) as usize).min(n - 1)
}

/// Byte ranges of the lines (with their newline).
fn lines(b: &[u8]) -> Vec<(usize, usize)> {
    let mut out = Vec::new();
    let mut s = 0;
    for (i, &c) in b.iter().enumerate() {
        if c == b'\n' {
            out.push((s, i + 1));
            s = i + 1;
        }
    }
    if s < b.len() {
        out.push((s, b.len()));
    }
    out
}

/// Byte ranges of maximal runs matching `pred`.
fn runs(b: &[u8], pred: impl Fn(u8) -> bool) -> Vec<(usize, usize)> {
    let mut out = Vec::new();
    let mut i = 0;
    while i < b.len() {
        if pred(b[i]) {
            let s = i;
            while i < b.len() && pred(b[i]) {
                i += 1;
            }
            out.push((s, i));
        } else {
            i += 1;
        }
    }
    out
}

/// `b` with ranges `x` < `y` (disjoint) exchanged.
fn swap(b: &[u8], x: (usize, usize), y: (usize, usize)) -> Vec<u8> {
    let (x, y) = if x.0 <= y.0 { (x, y) } else { (y, x) };
    if x.1 > y.0 {
        return b.to_vec();
    }
    [
        &b[..x.0],
        &b[y.0..y.1],
        &b[x.1..y.0],
        &b[x.0..x.1],
        &b[y.1..],
    ]
    .concat()
}

/// Applies one mutation.
pub fn apply(b: &[u8], m: &Mutation) -> Vec<u8> {
    let n = b.len();
    match *m {
        Mutation::Flip { at, xor } => {
            let mut v = b.to_vec();
            if n > 0 {
                v[pick(at, n)] ^= xor;
            }
            v
        }
        Mutation::Truncate { at } => b[..index(at, n)].to_vec(),
        Mutation::Duplicate {
            at,
            lines: k,
            times,
        } => {
            let ls = lines(b);
            if ls.is_empty() {
                return b.to_vec();
            }
            let i = pick(at, ls.len());
            let j = (i + k).min(ls.len()) - 1;
            let (s, e) = (ls[i].0, ls[j].1);
            let mut v = b[..e].to_vec();
            // at most a little beyond the readers' size limit: repeats compound over mutations
            let cap = (CAP_BYTES.saturating_sub(n) / (e - s).max(1)).min(times);
            for _ in 0..cap {
                v.extend_from_slice(&b[s..e]);
            }
            v.extend_from_slice(&b[e..]);
            v
        }
        Mutation::Delete { at, lines: k } => {
            let ls = lines(b);
            if ls.is_empty() {
                return b.to_vec();
            }
            let i = pick(at, ls.len());
            let j = (i + k).min(ls.len()) - 1;
            [&b[..ls[i].0], &b[ls[j].1..]].concat()
        }
        Mutation::SwapLines { a, b: c } => {
            let ls = lines(b);
            if ls.len() < 2 {
                return b.to_vec();
            }
            let (i, j) = (pick(a, ls.len()), pick(c, ls.len()));
            swap(b, ls[i], ls[j])
        }
        Mutation::SwapWords { a, b: c } => {
            let ws = runs(b, |c| c.is_ascii_alphabetic() || c == b'_');
            if ws.len() < 2 {
                return b.to_vec();
            }
            let (i, j) = (pick(a, ws.len()), pick(c, ws.len()));
            swap(b, ws[i], ws[j])
        }
        Mutation::Extreme { nth, value } => {
            let nums = runs(b, |c| {
                c.is_ascii_digit() || c == b'.' || c == b'e' || c == b'-'
            });
            let nums: Vec<_> = nums
                .into_iter()
                .filter(|&(s, e)| b[s..e].iter().any(u8::is_ascii_digit))
                .collect();
            match nums.get(nth % nums.len().max(1)) {
                Some(&(s, e)) => [&b[..s], EXTREMES[value].as_bytes(), &b[e..]].concat(),
                None => b.to_vec(),
            }
        }
        Mutation::InvalidUtf8 { at } => {
            let i = index(at, n);
            [&b[..i], &[0xff, 0xfe, 0xc3][..], &b[i..]].concat()
        }
        Mutation::Insert { at, snippet } => {
            let i = index(at, n);
            [&b[..i], SNIPPETS[snippet].as_bytes(), &b[i..]].concat()
        }
    }
}

/// The seed with every mutation applied in turn.
pub fn apply_all(seed: &[u8], muts: &[Mutation]) -> Vec<u8> {
    muts.iter().fold(seed.to_vec(), |b, m| apply(&b, m))
}

#[test]
fn mutations_do_what_they_say() {
    let t = b"a = 1\nb = 2.5\n";
    let dup = Mutation::Duplicate {
        at: 0.0,
        lines: 1,
        times: 2,
    };
    let cases: [(Mutation, &[u8]); 6] = [
        (Mutation::Truncate { at: 6.0 / 14.0 }, b"a = 1\n"),
        (Mutation::SwapLines { a: 0.0, b: 0.99 }, b"b = 2.5\na = 1\n"),
        (Mutation::Extreme { nth: 1, value: 0 }, b"a = 1\nb = NaN\n"),
        (dup, b"a = 1\na = 1\na = 1\nb = 2.5\n"),
        (Mutation::Delete { at: 0.0, lines: 1 }, b"b = 2.5\n"),
        (Mutation::SwapWords { a: 0.0, b: 0.99 }, b"b = 1\na = 2.5\n"),
    ];
    for (m, want) in cases {
        assert_eq!(apply(t, &m), want.to_vec(), "{m:?}");
    }
}
