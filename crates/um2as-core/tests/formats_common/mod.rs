//! What the marker-format tests share: TRC text in OpenSim's style.

/// A TRC text with the given unit and coordinate texts, OpenSim style: trailing tabs on the
/// label, coordinate and data rows, and CRLF line ends.
pub fn trc_text(unit: &str, rows: &[[&str; 6]]) -> String {
    let mut s = format!(
        "PathFileType\t4\t(X/Y/Z)\tw.trc\r\nDataRate\tCameraRate\tNumFrames\tNumMarkers\tUnits\tOrigDataRate\tOrigDataStartFrame\tOrigNumFrames\r\n\
         200\t200\t{}\t2\t{unit}\t200\t1\t{}\r\nFrame#\tTime\tC7\t\t\tT10\t\t\t\r\n\t\tX1\tY1\tZ1\tX2\tY2\tZ2\t\r\n\r\n",
        rows.len(),
        rows.len()
    );
    for (k, r) in rows.iter().enumerate() {
        s += &format!("{}\t{}\t{}\t\r\n", k + 1, k as f64 / 200.0, r.join("\t"));
    }
    s
}
