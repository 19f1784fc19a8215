//! A small, stable 128-bit content hash (FNV-1a): cache keys and cache-file checksums must not
//! change between Rust releases, which rules out `std`'s `DefaultHasher`. Not cryptographic.

const OFFSET: u128 = 0x6c62_272e_07bb_0142_62b8_2175_6295_c58d;
const PRIME: u128 = 0x0000_0000_0100_0000_0000_0000_0000_013b;

/// An incremental FNV-1a 128 hasher.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Fnv128(u128);

impl Default for Fnv128 {
    fn default() -> Self {
        Self(OFFSET)
    }
}

impl Fnv128 {
    /// Feeds bytes.
    pub(crate) fn write(&mut self, bytes: &[u8]) -> &mut Self {
        for &b in bytes {
            self.0 ^= b as u128;
            self.0 = self.0.wrapping_mul(PRIME);
        }
        self
    }

    /// Feeds a `u32` (little-endian).
    pub(crate) fn write_u32(&mut self, v: u32) -> &mut Self {
        self.write(&v.to_le_bytes())
    }

    /// The hash so far.
    pub(crate) fn finish(&self) -> u128 {
        self.0
    }
}

/// The hash of one byte string.
pub(crate) fn fnv128(bytes: &[u8]) -> u128 {
    Fnv128::default().write(bytes).finish()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn matches_the_published_fnv1a_128_vectors() {
        assert_eq!(fnv128(b""), OFFSET);
        assert_eq!(fnv128(b"a"), 0xd228_cb69_6f1a_8caf_7891_2b70_4e4a_8964);
    }
}
