//! The chart-spec trait every figure implements, and the one pipeline that checks, titles,
//! draws and writes it.
//!
//! A figure is a small struct borrowing its input that implements [`ChartSpec`]: its
//! [`Sheet`] (which [`Figure`], the title, the grid of panels), its legend (if any), the check
//! its input must pass, and the drawing of its panels in the area left below the title and
//! legend. Its public `render_*` function (in `api.rs`) is one line,
//! `Spec(input).render(opts, path)`; everything else (the input check first, option
//! validation, the font, title, legend, PNG or SVG backend, atomic write, thumbnail) happens
//! here, the same way for every figure.
//!
//! ```text
//! pub(crate) struct RaceFig<'a>(pub(crate) &'a RaceProfiles);
//!
//! impl ChartSpec for RaceFig<'_> {
//!     fn sheet(&self) -> Sheet {
//!         Sheet::new(Figure::Race, "Race memory: residual depth of the races")
//!     }
//!     fn legend(&self) -> Vec<LegendEntry> { /* optional */ }
//!     fn check(&self) -> Result<(), Rejected> {
//!         Rejected::if_empty(self.0.inner.is_empty() && self.0.outer.is_empty(), "profiles")
//!     }
//!     fn draw<DB: DrawingBackend>(&self, area: &Area<DB>, ctx: &Ctx) -> Result<(), PlotError> {
//!         /* the panels: Panel::new(x, y, xdesc, ydesc).caption(…).on(area, &ctx.theme)? … */
//!     }
//! }
//! ```

use std::borrow::Cow;
use std::path::Path;

use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};

use crate::render::{de, legend_row, LegendEntry};
use crate::style::{ensure_font, Theme, FONT, INK};
use crate::{Figure, FigureOptions, Format, PlotError};

/// What a figure needs while drawing.
pub(crate) struct Ctx<'o> {
    pub opts: &'o FigureOptions,
    pub theme: Theme,
}

/// Why a figure's input cannot be drawn; [`ChartSpec::render`] names the figure.
#[derive(Debug)]
pub(crate) enum Rejected {
    /// A field is present but unusable ([`PlotError::InvalidData`]).
    Invalid {
        /// The offending field of the input type.
        field: String,
        /// The rule it breaks.
        reason: String,
    },
    /// Something the figure needs is absent ([`PlotError::MissingData`]).
    Missing {
        /// What is missing, in words a user can act on.
        what: &'static str,
    },
}

impl Rejected {
    /// `field` breaks the rule `reason`.
    pub fn invalid(field: impl Into<String>, reason: impl Into<String>) -> Self {
        Rejected::Invalid {
            field: field.into(),
            reason: reason.into(),
        }
    }

    /// `what` is missing.
    pub fn missing(what: &'static str) -> Self {
        Rejected::Missing { what }
    }

    /// `Err` (`field` is empty) when `empty`.
    pub fn if_empty(empty: bool, field: &str) -> Result<(), Self> {
        if empty {
            Err(Rejected::invalid(field, "is empty"))
        } else {
            Ok(())
        }
    }

    fn into_error(self, figure: Figure) -> PlotError {
        match self {
            Rejected::Invalid { field, reason } => {
                PlotError::invalid(figure.name(), &field, reason)
            }
            Rejected::Missing { what } => PlotError::missing(figure.name(), what),
        }
    }
}

/// A drawing area in pixel coordinates.
pub(crate) type Area<DB> = DrawingArea<DB, Shift>;

/// What every figure states about its page: which figure it is, its title and its grid of
/// panels.
pub(crate) struct Sheet {
    /// The figure in the catalogue: its name in errors, its default size.
    figure: Figure,
    /// The title's first part; the case from [`FigureOptions::title`] follows it.
    title: Cow<'static, str>,
    /// Panels across and down, to scale fonts.
    grid: (u32, u32),
    /// Default height (px) for figures that grow with their input; `None` for
    /// [`Figure::default_size`]. An explicit [`FigureOptions::height`] wins.
    default_height: Option<u32>,
}

impl Sheet {
    /// The page of `figure`, titled `title`, one panel.
    pub fn new(figure: Figure, title: impl Into<Cow<'static, str>>) -> Self {
        Sheet {
            figure,
            title: title.into(),
            grid: (1, 1),
            default_height: None,
        }
    }

    /// The same page holding `cols` × `rows` panels.
    pub fn grid(self, cols: u32, rows: u32) -> Self {
        Sheet {
            grid: (cols, rows),
            ..self
        }
    }

    /// The same page, `height` px high unless the options say otherwise.
    pub fn default_height(self, height: Option<u32>) -> Self {
        Sheet {
            default_height: height,
            ..self
        }
    }
}

/// One figure: what it shows and what its input must satisfy. The provided
/// [`ChartSpec::render`] does the rest, identically for every figure.
pub(crate) trait ChartSpec {
    /// Which figure, its title and its panel grid.
    fn sheet(&self) -> Sheet;

    /// The legend strip drawn under the title; none when empty.
    fn legend(&self) -> Vec<LegendEntry> {
        Vec::new()
    }

    /// Rejects input the figure cannot draw (empty, too short, mismatched lengths) before
    /// anything is drawn or written.
    fn check(&self) -> Result<(), Rejected>;

    /// Draws the panels in `area`, what is left below the title and legend.
    fn draw<DB: DrawingBackend>(&self, area: &Area<DB>, ctx: &Ctx) -> Result<(), PlotError>;

    /// Checks the input, draws the figure and writes it to `path` in `opts.format`; nothing is
    /// left at `path` on error.
    fn render(&self, opts: &FigureOptions, path: impl AsRef<Path>) -> Result<(), PlotError>
    where
        Self: Sized,
    {
        let sheet = self.sheet();
        let figure = sheet.figure;
        self.check().map_err(|r| r.into_error(figure))?;
        let opts = match sheet.default_height {
            Some(h) if opts.height.is_none() => Cow::Owned(FigureOptions {
                height: Some(h),
                ..opts.clone()
            }),
            _ => Cow::Borrowed(opts),
        };
        draw_and_write(self, &sheet, &opts, path.as_ref()).map_err(|mut e| {
            if let PlotError::Drawing { figure: f, .. } = &mut e {
                if f.is_empty() {
                    *f = figure.name().to_string();
                }
            }
            e
        })
    }
}

/// Title, legend and panels of `spec` on a white `root`.
fn draw_all<S: ChartSpec, DB: DrawingBackend>(
    spec: &S,
    title: &str,
    root: &Area<DB>,
    ctx: &Ctx,
) -> Result<(), PlotError> {
    root.fill(&WHITE).map_err(de)?;
    let area = titled(root, ctx, title)?;
    let area = legend_row(&area, &ctx.theme, &spec.legend())?;
    spec.draw(&area, ctx)?;
    root.present().map_err(de)
}

/// Draws `spec` and writes it to `path` in `opts.format`; nothing is left at `path` on error.
fn draw_and_write<S: ChartSpec>(
    spec: &S,
    sheet: &Sheet,
    opts: &FigureOptions,
    path: &Path,
) -> Result<(), PlotError> {
    opts.validate()?;
    ensure_font()?;
    let (dw, dh) = sheet.figure.default_size();
    let (w, h) = (opts.width.unwrap_or(dw), opts.height.unwrap_or(dh));
    let bytes = match opts.format {
        Format::Png => encode_png(&rgb_pixels(spec, sheet, opts, w, h)?, w, h, path)?,
        Format::Svg => {
            let mut s = String::new();
            {
                let root = SVGBackend::with_string(&mut s, (w, h)).into_drawing_area();
                draw_all(spec, &sheet.title, &root, &theme_ctx(sheet, opts, w, h))?;
            }
            s.into_bytes()
        }
    };
    write_atomic(path, &bytes)?;
    if opts.format == Format::Png {
        keep_thumbnail(spec, sheet, opts, (w, h), path);
    }
    Ok(())
}

/// The context of `sheet` drawn `w` × `h` px: the options and the text sizes for that size.
fn theme_ctx<'o>(sheet: &Sheet, opts: &'o FigureOptions, w: u32, h: u32) -> Ctx<'o> {
    let (cols, rows) = sheet.grid;
    Ctx {
        opts,
        theme: Theme::new(w, h, cols, rows),
    }
}

/// The RGB pixels of `spec` drawn `w` × `h` px.
fn rgb_pixels<S: ChartSpec>(
    spec: &S,
    sheet: &Sheet,
    opts: &FigureOptions,
    w: u32,
    h: u32,
) -> Result<Vec<u8>, PlotError> {
    let mut buf = vec![255u8; w as usize * h as usize * 3];
    {
        let root = BitMapBackend::with_buffer(&mut buf, (w, h)).into_drawing_area();
        draw_all(spec, &sheet.title, &root, &theme_ctx(sheet, opts, w, h))?;
    }
    Ok(buf)
}

/// When thumbnails are kept ([`crate::keep_thumbnails`]), keeps the thumbnail of the figure
/// just written to `path` at `size`: the figure drawn anew at the thumbnail's width, the
/// same aspect ratio, with the text sizes of that size (legible at the size it is shown, where
/// a shrunk copy of the full figure would shrink its text too). One that cannot be drawn is
/// not kept (the report then makes one from the file).
fn keep_thumbnail<S: ChartSpec>(
    spec: &S,
    sheet: &Sheet,
    opts: &FigureOptions,
    (w, h): (u32, u32),
    path: &Path,
) {
    let Some(max) = crate::thumbnail::kept_width() else {
        return;
    };
    let (tw, th) = thumbnail_size(w, h, max);
    let thumb = rgb_pixels(spec, sheet, opts, tw, th)
        .and_then(|rgb| crate::thumbnail::encode(&rgb, tw, th, path));
    if let Ok(t) = thumb {
        crate::thumbnail::keep(path, max, t);
    }
}

/// The size of the thumbnail at most `max` px wide of a `w` × `h` figure: the figure's own
/// size when it is narrow enough, else `max` wide at the same aspect ratio (rounded).
pub(crate) fn thumbnail_size(w: u32, h: u32, max: u32) -> (u32, u32) {
    if w <= max {
        return (w, h);
    }
    let th = (h as u64 * max as u64 + w as u64 / 2) / w as u64;
    (max, (th as u32).max(1))
}

fn encode_png(rgb: &[u8], w: u32, h: u32, path: &Path) -> Result<Vec<u8>, PlotError> {
    let mut out = Vec::with_capacity(rgb.len() / 8);
    let err = |e: png::EncodingError| PlotError::Encode {
        path: path.to_path_buf(),
        message: e.to_string(),
    };
    let mut enc = png::Encoder::new(&mut out, w, h);
    enc.set_color(png::ColorType::Rgb);
    enc.set_depth(png::BitDepth::Eight);
    // fast deflate, but adaptive row filters: 1.6× smaller files for 2.4× the encoding time
    // of unfiltered rows (measured on the reproduce figures, docs/performance.md)
    enc.set_deflate_compression(png::DeflateCompression::FdeflateUltraFast);
    enc.set_filter(png::Filter::Adaptive);
    // 1 px = 0.1 mm at 254 dpi would be odd; record 300 dpi for print layout.
    enc.set_pixel_dims(Some(png::PixelDimensions {
        xppu: 11811,
        yppu: 11811,
        unit: png::Unit::Meter,
    }));
    let mut wr = enc.write_header().map_err(err)?;
    wr.write_image_data(rgb).map_err(err)?;
    wr.finish().map_err(err)?;
    Ok(out)
}

fn write_atomic(path: &Path, bytes: &[u8]) -> Result<(), PlotError> {
    let io = |source| PlotError::Io {
        path: path.to_path_buf(),
        source,
    };
    if let Some(dir) = path.parent() {
        if !dir.as_os_str().is_empty() {
            std::fs::create_dir_all(dir).map_err(io)?;
        }
    }
    let mut tmp = path.as_os_str().to_owned();
    tmp.push(".partial");
    std::fs::write(&tmp, bytes).map_err(io)?;
    std::fs::rename(&tmp, path).map_err(|e| {
        let _ = std::fs::remove_file(&tmp);
        io(e)
    })
}

/// Puts the figure title on top (figure name, then the case from the options) and
/// returns the area below, with margins.
fn titled<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    ctx: &Ctx,
    name: &str,
) -> Result<DrawingArea<DB, Shift>, PlotError> {
    let th = &ctx.theme;
    let text = match &ctx.opts.title {
        Some(t) if !t.is_empty() => format!("{name} — {t}"),
        _ => name.to_string(),
    };
    let area = root.margin(th.margin / 2, th.margin / 2, th.margin, th.margin);
    let (w, _) = area.dim_in_pixel();
    let fits = |size: f64, t: &str| {
        let font: TextStyle = (FONT, size, FontStyle::Bold).into_font().into();
        area.estimate_text_size(t, &font)
            .map(|(tw, _)| tw <= w)
            .unwrap_or(true)
    };
    // One line if it fits (shrinking up to 20 %), else the case on a second line.
    let mut size = th.title;
    while !fits(size, &text) && size > th.title * 0.8 {
        size *= 0.95;
    }
    let lines: Vec<String> = if fits(size, &text) {
        vec![text]
    } else {
        size = th.title;
        let mut v: Vec<String> = text.splitn(2, " — ").map(str::to_string).collect();
        for l in v.iter_mut() {
            while !fits(size, l) && size > th.title * 0.5 {
                size *= 0.95;
            }
        }
        v
    };
    let font = (FONT, size, FontStyle::Bold).into_font().color(&INK);
    let line_h = (size * 1.25) as i32;
    for (i, l) in lines.iter().enumerate() {
        area.draw(&Text::new(
            l.clone(),
            (w as i32 / 2, i as i32 * line_h),
            font.clone().pos(Pos::new(HPos::Center, VPos::Top)),
        ))
        .map_err(de)?;
    }
    let used = (line_h * lines.len() as i32) as u32 + th.margin / 2;
    Ok(area.split_vertically(used).1)
}
