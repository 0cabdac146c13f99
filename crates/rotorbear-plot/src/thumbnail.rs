//! Small copies of rendered PNG figures, for reports that embed them.
//!
//! While [`keep_thumbnails`] is on, every PNG figure drawn is drawn a second time at the
//! thumbnail's width, with the text sizes of that size, and kept in memory for
//! [`take_thumbnail`]: the way to embed a figure legibly. For a PNG on disk (drawn by an
//! earlier process), [`png_thumbnail`] shrinks a PNG by the smallest integer factor that brings it within a
//! width, averaging each factor × factor block of pixels (a box filter: thin lines fade
//! instead of vanishing, text stays legible down to about a third of the size), and encodes
//! it with the default deflate setting and adaptive row filters. A 2400 × 1250 panel of
//! 0.8 MB becomes an 800 × 417 one of about 0.1 MB. (The strongest setting, used before, made
//! `reproduce`'s 82 thumbnails no smaller — 5 104 528 bytes against the default's 5 103 271 —
//! in three times the time: 2.2 s against 0.7 s of one core.)

use std::collections::HashMap;
use std::path::{Path, PathBuf};
use std::sync::Mutex;

use crate::PlotError;

/// The thumbnails kept while figures are drawn ([`keep_thumbnails`]): their width and, by
/// the path each figure was written to, the thumbnail.
static KEPT: Mutex<Option<Kept>> = Mutex::new(None);

/// (thumbnail width, thumbnail by figure path).
type Kept = (u32, HashMap<PathBuf, Vec<u8>>);

/// From now on every PNG figure this process draws also leaves its thumbnail at most
/// `max_width` wide in memory until [`take_thumbnail`] takes it; `None` stops that and drops
/// the ones not taken. The thumbnail is the figure drawn a second time at that width (same
/// aspect ratio), with the text sizes of a figure that size: its tick labels stay at least
/// 12 px high where a copy shrunk from the full figure ([`png_thumbnail`]) would shrink them
/// with it (a 2400 px panel figure's 21 px ticks to 7 px at 800 px).
pub fn keep_thumbnails(max_width: Option<u32>) {
    let mut kept = KEPT.lock().unwrap_or_else(|e| e.into_inner());
    *kept = max_width.filter(|&w| w > 0).map(|w| (w, HashMap::new()));
}

/// The thumbnail kept for the figure written to `path` (see [`keep_thumbnails`]), if its
/// width is `max_width`; None when none was kept (then [`png_thumbnail`] of the file).
pub fn take_thumbnail(path: &Path, max_width: u32) -> Option<Vec<u8>> {
    let mut kept = KEPT.lock().unwrap_or_else(|e| e.into_inner());
    match kept.as_mut() {
        Some((w, map)) if *w == max_width => map.remove(path),
        _ => None,
    }
}

/// Files the thumbnail kept for `from` under `to` (the figure was moved there).
pub fn move_thumbnail(from: &Path, to: &Path) {
    let mut kept = KEPT.lock().unwrap_or_else(|e| e.into_inner());
    if let Some((_, map)) = kept.as_mut() {
        if let Some(t) = map.remove(from) {
            map.insert(to.to_path_buf(), t);
        }
    }
}

/// The width of the thumbnails being kept, if they are ([`keep_thumbnails`]).
pub(crate) fn kept_width() -> Option<u32> {
    KEPT.lock()
        .unwrap_or_else(|e| e.into_inner())
        .as_ref()
        .map(|(w, _)| *w)
}

/// Keeps `thumbnail`, made at most `width` wide, for the figure written to `path`, if
/// thumbnails of that width are still kept.
pub(crate) fn keep(path: &Path, width: u32, thumbnail: Vec<u8>) {
    let mut kept = KEPT.lock().unwrap_or_else(|e| e.into_inner());
    if let Some((kw, map)) = kept.as_mut() {
        if *kw == width {
            map.insert(path.to_path_buf(), thumbnail);
        }
    }
}

/// A thumbnail of the PNG `bytes` (8-bit RGB or RGBA, as this crate writes them; other PNGs
/// are converted) at most `max_width` pixels wide; `path` names the source in errors. The
/// result is an 8-bit RGB PNG; a figure already narrow enough is only re-encoded.
pub fn png_thumbnail(bytes: &[u8], max_width: u32, path: &Path) -> Result<Vec<u8>, PlotError> {
    let bad = |message: String| PlotError::Encode {
        path: path.to_path_buf(),
        message,
    };
    if max_width == 0 {
        return Err(PlotError::InvalidOption {
            option: "max_width".into(),
            value: "0".into(),
            reason: "must be at least 1 px".into(),
        });
    }
    let mut decoder = png::Decoder::new(std::io::Cursor::new(bytes));
    decoder.set_transformations(png::Transformations::EXPAND | png::Transformations::STRIP_16);
    let mut reader = decoder
        .read_info()
        .map_err(|e| bad(format!("not a readable PNG: {e}")))?;
    let size = reader
        .output_buffer_size()
        .ok_or_else(|| bad("too large to decode in memory".into()))?;
    let mut buf = vec![0; size];
    let info = reader
        .next_frame(&mut buf)
        .map_err(|e| bad(format!("not a readable PNG: {e}")))?;
    let (w, h) = (info.width as usize, info.height as usize);
    let channels = match info.color_type {
        png::ColorType::Grayscale => 1,
        png::ColorType::GrayscaleAlpha => 2,
        png::ColorType::Rgb => 3,
        png::ColorType::Rgba => 4,
        png::ColorType::Indexed => return Err(bad("indexed PNG after expansion".into())),
    };
    shrink(&buf, w, h, channels, max_width, path)
}

/// The thumbnail of an image of `w` × `h` pixels of `channels` bytes each (1, 2: grey,
/// 3, 4: RGB, alpha ignored) at most `max_width` wide, as [`png_thumbnail`] makes it.
fn shrink(
    buf: &[u8],
    w: usize,
    h: usize,
    channels: usize,
    max_width: u32,
    path: &Path,
) -> Result<Vec<u8>, PlotError> {
    let rgb = |x: usize, y: usize| -> [u32; 3] {
        let p = &buf[(y * w + x) * channels..][..channels];
        match channels {
            1 | 2 => [p[0] as u32; 3],
            _ => [p[0] as u32, p[1] as u32, p[2] as u32],
        }
    };
    let factor = (w as u32).div_ceil(max_width).max(1) as usize;
    let (tw, th) = (w.div_ceil(factor), h.div_ceil(factor));
    let mut out = Vec::with_capacity(tw * th * 3);
    for ty in 0..th {
        let ys = ty * factor..((ty + 1) * factor).min(h);
        for tx in 0..tw {
            let xs = tx * factor..((tx + 1) * factor).min(w);
            let mut sum = [0u32; 3];
            for y in ys.clone() {
                for x in xs.clone() {
                    let p = rgb(x, y);
                    for c in 0..3 {
                        sum[c] += p[c];
                    }
                }
            }
            let n = (ys.len() * xs.len()) as u32;
            // rounded mean
            out.extend(sum.map(|s| ((s + n / 2) / n) as u8));
        }
    }
    encode(&out, tw as u32, th as u32, path)
}

/// The `w` × `h` RGB pixels `rgb` as a thumbnail's PNG; `path` names the figure in errors.
pub(crate) fn encode(rgb: &[u8], w: u32, h: u32, path: &Path) -> Result<Vec<u8>, PlotError> {
    let enc_err = |e: png::EncodingError| PlotError::Encode {
        path: path.to_path_buf(),
        message: e.to_string(),
    };
    let mut png_out = Vec::with_capacity(rgb.len() / 4);
    let mut enc = png::Encoder::new(&mut png_out, w, h);
    enc.set_color(png::ColorType::Rgb);
    enc.set_depth(png::BitDepth::Eight);
    // deflate level 2 with adaptive row filters: 0.37 s for the 82 thumbnails of a
    // `reproduce`, 6.7 MB, against 0.98 s and 6.2 MB at level 6 (docs/performance.md)
    enc.set_deflate_compression(png::DeflateCompression::Level(2));
    enc.set_filter(png::Filter::Adaptive);
    let mut wr = enc.write_header().map_err(enc_err)?;
    wr.write_image_data(rgb).map_err(enc_err)?;
    wr.finish().map_err(enc_err)?;
    Ok(png_out)
}
