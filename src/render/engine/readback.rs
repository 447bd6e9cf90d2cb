//! Readback of a rendered texture: wgpu pads each row of a copy to 256 bytes.

/// Bytes per row of a readback buffer: `width * 4` rounded up to
/// `wgpu::COPY_BYTES_PER_ROW_ALIGNMENT` (256).
pub fn padded_bytes_per_row(width: u32) -> u32 {
    let unpadded = width * 4;
    let align = wgpu::COPY_BYTES_PER_ROW_ALIGNMENT;
    unpadded.div_ceil(align) * align
}

/// Copy `height` rows of `width * 4` bytes out of a padded buffer.
pub fn unpad_rows(padded: &[u8], width: u32, height: u32) -> Vec<u8> {
    let stride = padded_bytes_per_row(width) as usize;
    let row = width as usize * 4;
    let mut out = Vec::with_capacity(row * height as usize);
    for y in 0..height as usize {
        out.extend_from_slice(&padded[y * stride..y * stride + row]);
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn row_padding() {
        assert_eq!(padded_bytes_per_row(64), 256);
        assert_eq!(padded_bytes_per_row(65), 512);
        assert_eq!(padded_bytes_per_row(1), 256);
        assert_eq!(padded_bytes_per_row(300), 1280);
        assert_eq!(padded_bytes_per_row(1024), 4096);
        let w = 3;
        let stride = padded_bytes_per_row(w) as usize;
        let mut buf = vec![0xEEu8; stride * 2];
        for y in 0..2 {
            for x in 0..(w as usize * 4) {
                buf[y * stride + x] = (y * 100 + x) as u8;
            }
        }
        let out = unpad_rows(&buf, w, 2);
        assert_eq!(out.len(), 24);
        assert_eq!(out[0], 0);
        assert_eq!(out[11], 11);
        assert_eq!(out[12], 100);
        assert!(!out.contains(&0xEE));
    }
}
