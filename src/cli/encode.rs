//! `hexevo encode`.
