//! Fixed designs for tests that need a chromosome without running the GA.

use hexevo::ga::Chromosome;

/// One enabled sensor: slot (0-3 tactile, 4-7 IR, 8-11 UV), angle in degrees, range code
/// (0..=31, ignored for tactile slots) and the gait of its rule.
pub type Slot = (usize, u32, u32, u32);

/// A chromosome with `slots` on and `default_gait` (layout: docs/model.md, "Chromosome").
pub fn design(slots: &[Slot], default_gait: u32) -> Chromosome {
    let mut c = Chromosome::default();
    for &(s, angle, range, gait) in slots {
        c.set_bit(s, true);
        c.set_value(12 + 9 * s, 21 + 9 * s, angle);
        if s >= 4 {
            c.set_value(120 + 5 * (s - 4), 125 + 5 * (s - 4), range);
        }
        c.set_value(160 + 4 * s, 164 + 4 * s, gait);
    }
    c.set_value(208, 212, default_gait);
    c
}

/// Front UV sensor (slot 8, range 31, straight), default right-7: turns until it sees the
/// goal, then walks to it.
pub fn seeker() -> Chromosome {
    design(&[(8, 0, 31, 0)], 14)
}

/// [`seeker`] as the 212-character bit string `--chromosome` takes, written out by hand
/// (not by the library's encoder, which the tests that print a chromosome check against it).
pub const SEEKER_BITS: &str = concat!(
    // sensors on: slot 8 only
    "000000001000",
    // angles (9 bits per slot): all 0
    "000000000000000000000000000000000000000000000000000000000000000000000000000000000000000000000000000000000000",
    // ranges (5 bits per IR/UV slot): slot 8's is 31
    "0000000000000000000011111000000000000000",
    // rule gaits (4 bits per slot): all 0, straight
    "000000000000000000000000000000000000000000000000",
    // default gait: 14, right-7
    "1110",
);

/// [`SEEKER_BITS`] as an owned string.
pub fn seeker_bits() -> String {
    SEEKER_BITS.to_string()
}

/// Every kind on: a tactile feeler (left-3 when touching), an IR cone (right-2) and two UV
/// cones (straight), default right-5.
pub fn mixed() -> Chromosome {
    design(
        &[
            (0, 20, 0, 3),
            (5, 300, 12, 9),
            (8, 0, 31, 0),
            (10, 40, 20, 0),
        ],
        12,
    )
}

/// Two feelers and a UV cone, default left-6.
pub fn feelers() -> Chromosome {
    design(&[(1, 340, 0, 10), (2, 45, 0, 4), (9, 10, 28, 0)], 6)
}
