//! angles_csv (in progress).
