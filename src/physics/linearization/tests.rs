//! Tests of the harmonic linearization.
