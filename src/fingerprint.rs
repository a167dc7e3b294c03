//! A stable fingerprint of bytes (FNV-1a, 64 bits): what a reader feeds of the files it read,
//! so that a result can be matched to the exact inputs it came from (std's hasher is not
//! promised to be stable across builds and platforms).

/// FNV-1a, 64 bits.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Fnv(pub u64);

impl Default for Fnv {
    fn default() -> Self {
        Self::new()
    }
}

impl Fnv {
    /// The empty hash.
    pub fn new() -> Self {
        Fnv(0xcbf2_9ce4_8422_2325)
    }

    /// Feeds `bytes`, their length first (so that the boundaries between the parts count).
    pub fn feed(&mut self, bytes: &[u8]) {
        for b in (bytes.len() as u64).to_le_bytes().iter().chain(bytes) {
            self.0 ^= u64::from(*b);
            self.0 = self.0.wrapping_mul(0x0000_0100_0000_01b3);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn parts_and_their_boundaries_count() {
        let (mut a, mut b) = (Fnv::new(), Fnv::new());
        a.feed(b"ab");
        a.feed(b"c");
        b.feed(b"a");
        b.feed(b"bc");
        assert_ne!(a, b);
        let mut c = Fnv::new();
        c.feed(b"ab");
        c.feed(b"c");
        assert_eq!(a, c);
    }
}
