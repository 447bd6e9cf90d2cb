//! Code shared by the integration tests (each test file that needs it says `mod common;`).
#![allow(dead_code)]

pub mod cli;
pub mod designs;
pub mod golden;
pub mod pixels;
pub mod process;
pub mod replication;
pub mod run;
pub mod studio;
