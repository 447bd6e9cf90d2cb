//! The 212-bit chromosome (docs/model.md, "Chromosome"): 34 fields, each most significant bit first.

use std::fmt;

use crate::sim::sensor::{Design, SensorGene, SensorKind, SLOT_COUNT};

/// Chromosome length in bits.
pub const BITS: usize = 212;
const WORDS: usize = 4;

/// What a field of the chromosome encodes.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum FieldKind {
    /// The 12 enable bits.
    Enable,
    /// A sensor's 9-bit angle.
    Angle(usize),
    /// A light sensor's 5-bit range (slot 4..11).
    Range(usize),
    /// A rule's 4-bit gait (rule 0..12).
    Gait(usize),
}

/// One field: `[from, to)` in bit positions.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Field {
    /// What it encodes.
    pub kind: FieldKind,
    /// First bit.
    pub from: usize,
    /// One past the last bit.
    pub to: usize,
}

impl Field {
    /// Number of bits.
    pub fn len(&self) -> usize {
        self.to - self.from
    }

    /// Whether the field has no bits (never, for the layout's fields).
    pub fn is_empty(&self) -> bool {
        self.to == self.from
    }
}

/// First bit of the angle fields.
pub const ANGLES_FROM: usize = 12;
/// First bit of the range fields.
pub const RANGES_FROM: usize = 120;
/// First bit of the gait fields.
pub const GAITS_FROM: usize = 160;

/// The 34 fields in chromosome order.
pub fn fields() -> &'static [Field; 34] {
    static FIELDS: std::sync::OnceLock<[Field; 34]> = std::sync::OnceLock::new();
    FIELDS.get_or_init(|| {
        let mut v = Vec::with_capacity(34);
        v.push(Field {
            kind: FieldKind::Enable,
            from: 0,
            to: 12,
        });
        for s in 0..12 {
            let from = ANGLES_FROM + 9 * s;
            v.push(Field {
                kind: FieldKind::Angle(s),
                from,
                to: from + 9,
            });
        }
        for s in 4..12 {
            let from = RANGES_FROM + 5 * (s - 4);
            v.push(Field {
                kind: FieldKind::Range(s),
                from,
                to: from + 5,
            });
        }
        for r in 0..13 {
            let from = GAITS_FROM + 4 * r;
            v.push(Field {
                kind: FieldKind::Gait(r),
                from,
                to: from + 4,
            });
        }
        v.try_into().expect("34 fields")
    })
}

/// A 212-bit chromosome. Bit `p` (0-based, the `p`-th character of the text form) is bit
/// `p % 64` of word `p / 64`.
#[derive(Clone, Copy, PartialEq, Eq, Hash, Default)]
pub struct Chromosome {
    words: [u64; WORDS],
}

/// Why a chromosome's text form was rejected.
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
pub enum ParseError {
    /// Wrong number of characters.
    #[error("chromosome has {0} characters, expected {BITS} characters of 0/1")]
    Length(usize),
    /// A character other than 0 or 1.
    #[error("chromosome has {ch:?} at position {pos}, expected only 0 or 1")]
    Character {
        /// The character found.
        ch: char,
        /// Its 0-based position.
        pos: usize,
    },
}

impl Chromosome {
    /// Builds from 4 words, masking bits past 212.
    pub fn from_words(mut words: [u64; WORDS]) -> Self {
        words[WORDS - 1] &= (1u64 << (BITS - 192)) - 1;
        Self { words }
    }

    /// The raw words.
    pub fn words(&self) -> [u64; WORDS] {
        self.words
    }

    /// Bit `p`.
    #[inline]
    pub fn bit(&self, p: usize) -> bool {
        self.words[p / 64] >> (p % 64) & 1 == 1
    }

    /// Sets bit `p`.
    #[inline]
    pub fn set_bit(&mut self, p: usize, v: bool) {
        let m = 1u64 << (p % 64);
        if v {
            self.words[p / 64] |= m;
        } else {
            self.words[p / 64] &= !m;
        }
    }

    /// Flips bit `p`.
    #[inline]
    pub fn flip(&mut self, p: usize) {
        self.words[p / 64] ^= 1u64 << (p % 64);
    }

    /// The unsigned value of bits `[from, to)`, most significant bit first.
    pub fn value(&self, from: usize, to: usize) -> u32 {
        (from..to).fold(0, |v, p| v << 1 | self.bit(p) as u32)
    }

    /// Writes `value` into bits `[from, to)`, most significant bit first.
    pub fn set_value(&mut self, from: usize, to: usize, value: u32) {
        let n = to - from;
        for (k, p) in (from..to).enumerate() {
            self.set_bit(p, value >> (n - 1 - k) & 1 == 1);
        }
    }

    /// `a`'s bits where `mask` is set, `b`'s elsewhere.
    pub fn splice(a: &Self, b: &Self, mask: &Self) -> Self {
        let mut words = [0; WORDS];
        for (i, w) in words.iter_mut().enumerate() {
            *w = (a.words[i] & mask.words[i]) | (b.words[i] & !mask.words[i]);
        }
        Self { words }
    }

    /// Parses the 212-character text form.
    pub fn parse(text: &str) -> Result<Self, ParseError> {
        let text = text.trim();
        let n = text.chars().count();
        let mut c = Self::default();
        for (pos, ch) in text.chars().enumerate() {
            match ch {
                '0' => {}
                '1' if pos < BITS => c.set_bit(pos, true),
                '1' => {}
                ch => return Err(ParseError::Character { ch, pos }),
            }
        }
        if n != BITS {
            return Err(ParseError::Length(n));
        }
        Ok(c)
    }

    /// The decoded design.
    pub fn decode(&self) -> Design {
        let mut sensors = [SensorGene {
            enabled: false,
            angle_deg: 0,
            range_code: 0,
            gait: 0,
        }; SLOT_COUNT];
        for (slot, s) in sensors.iter_mut().enumerate() {
            s.enabled = self.bit(slot);
            let v = self.value(ANGLES_FROM + 9 * slot, ANGLES_FROM + 9 * slot + 9);
            s.angle_deg = if v < 360 { v } else { v - 360 } as u16;
            if SensorKind::of_slot(slot) != SensorKind::Tactile {
                let from = RANGES_FROM + 5 * (slot - 4);
                s.range_code = self.value(from, from + 5) as u8;
            }
            s.gait = self.value(GAITS_FROM + 4 * slot, GAITS_FROM + 4 * slot + 4) as u8;
        }
        Design {
            sensors,
            default_gait: self.value(GAITS_FROM + 48, GAITS_FROM + 52) as u8,
        }
    }

    /// Encodes a design (angles as 0..359, the canonical of the two codes that decode alike).
    pub fn encode(design: &Design) -> Self {
        let mut c = Self::default();
        for (slot, s) in design.sensors.iter().enumerate() {
            c.set_bit(slot, s.enabled);
            let from = ANGLES_FROM + 9 * slot;
            c.set_value(from, from + 9, u32::from(s.angle_deg) % 360);
            if SensorKind::of_slot(slot) != SensorKind::Tactile {
                let from = RANGES_FROM + 5 * (slot - 4);
                c.set_value(from, from + 5, u32::from(s.range_code) & 31);
            }
            let from = GAITS_FROM + 4 * slot;
            c.set_value(from, from + 4, u32::from(s.gait) & 15);
        }
        c.set_value(
            GAITS_FROM + 48,
            GAITS_FROM + 52,
            u32::from(design.default_gait) & 15,
        );
        c
    }

    /// The raw 9-bit angle gene of `slot` (0..511; 360..511 point like 0..151), which
    /// [`Chromosome::decode`] folds into 0..359. `decode --json` reports it so that `encode`
    /// can give back the very same bits.
    pub fn angle_code(&self, slot: usize) -> u32 {
        let from = ANGLES_FROM + 9 * slot;
        self.value(from, from + 9)
    }

    /// Sets the raw 9-bit angle gene of `slot` (`code` below 512).
    pub fn set_angle_code(&mut self, slot: usize, code: u32) {
        debug_assert!(code < 512);
        let from = ANGLES_FROM + 9 * slot;
        self.set_value(from, from + 9, code);
    }

    /// Number of enable bits set.
    pub fn sensors_on(&self) -> u32 {
        (self.words[0] & 0xFFF).count_ones()
    }
}

impl fmt::Display for Chromosome {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let mut buf = [b'0'; BITS];
        for (p, b) in buf.iter_mut().enumerate() {
            *b += self.bit(p) as u8;
        }
        f.write_str(std::str::from_utf8(&buf).expect("ASCII"))
    }
}

impl fmt::Debug for Chromosome {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "Chromosome({self})")
    }
}

impl std::str::FromStr for Chromosome {
    type Err = ParseError;
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        Self::parse(s)
    }
}

impl serde::Serialize for Chromosome {
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        s.collect_str(self)
    }
}

impl<'de> serde::Deserialize<'de> for Chromosome {
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        let s = String::deserialize(d)?;
        Self::parse(&s).map_err(serde::de::Error::custom)
    }
}
