//! Shadow-model drivers, one per interface that has no driver of its own elsewhere, shared by
//! the test suite (which feeds them a seeded PRNG) and the cargo-fuzz targets in fuzz/ (which
//! feed them the fuzzer's input): what a driver decides comes from [`choices::Choices`], what
//! it checks after every call is the same in both.

pub mod choices;
pub mod fmi3;
pub mod me;
