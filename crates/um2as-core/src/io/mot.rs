//! mot (in progress).
