//! `symdyn circle`'s view of the motion: circle.gif (its size, frames and
//! timing) and view.html, which a real headless browser (Debian's
//! `chromium`) renders without script errors to a canvas that is not blank.
//!
//! The browser tests print a line starting `skipped:` and pass when
//! `/usr/bin/chromium` (or the browser named by `SYMDYN_CHROMIUM`) is not
//! installed (`apt-get install chromium`).

use std::io::Write as _;
use std::path::{Path, PathBuf};
use std::process::{Command, Output, Stdio};
use std::time::{Duration, Instant};

fn symdyn() -> Command {
    Command::new(env!("CARGO_BIN_EXE_symdyn"))
}

/// Runs `symdyn circle` with `args` into a new temporary directory.
fn circle(args: &[&str]) -> tempfile::TempDir {
    let dir = tempfile::tempdir().unwrap();
    let out = symdyn()
        .arg("circle")
        .args(args)
        .arg("--out")
        .arg(dir.path())
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}\n{}",
        String::from_utf8_lossy(&out.stdout),
        String::from_utf8_lossy(&out.stderr)
    );
    dir
}

#[cfg_attr(
    debug_assertions,
    ignore = "release only: a 4 s closed-loop simulation"
)]
#[test]
fn circle_gif_is_small_short_and_moving() {
    let dir = circle(&[]);
    let path = dir.path().join("circle.gif");
    let size = std::fs::metadata(&path).unwrap().len();
    assert!(
        (20_000..3_000_000).contains(&size),
        "{} is {size} bytes",
        path.display()
    );
    let mut options = gif::DecodeOptions::new();
    options.set_color_output(gif::ColorOutput::Indexed);
    let mut decoder = options
        .read_info(std::fs::File::open(&path).unwrap())
        .unwrap();
    let (w, h) = (decoder.width(), decoder.height());
    assert!(
        (400..=1200).contains(&w) && (200..=800).contains(&h),
        "{w} × {h}"
    );
    let palette = decoder.global_palette().unwrap().len() / 3;
    assert!(palette <= 256, "{palette} colours");
    let (mut frames, mut delay_cs, mut moving) = (0usize, 0u32, 0usize);
    while let Some(f) = decoder.read_next_frame().unwrap() {
        frames += 1;
        delay_cs += u32::from(f.delay);
        assert!(f.delay > 0, "frame {frames} has no delay");
        assert!(
            u32::from(f.left) + u32::from(f.width) <= u32::from(w)
                && u32::from(f.top) + u32::from(f.height) <= u32::from(h)
        );
        // Frames after the first store only what changed.
        if frames > 1 && u32::from(f.width) * u32::from(f.height) > 100 {
            moving += 1;
        }
    }
    // The 4 s lap at 12.5 frames per second, the last frame held.
    assert_eq!(frames, 51);
    assert!(
        (300..=1000).contains(&delay_cs),
        "{delay_cs} cs of animation"
    );
    assert!(
        moving >= frames * 3 / 4,
        "only {moving} of {frames} frames change"
    );
}

#[cfg_attr(
    debug_assertions,
    ignore = "release only: a 4 s closed-loop simulation"
)]
#[test]
fn no_plots_writes_no_animation() {
    let dir = circle(&["--no-plots"]);
    assert!(dir.path().join("circle.csv").exists());
    assert!(!dir.path().join("circle.gif").exists());
    assert!(!dir.path().join("view.html").exists());
}

#[cfg_attr(
    debug_assertions,
    ignore = "release only: a 4 s closed-loop simulation"
)]
#[test]
fn view_html_is_self_contained() {
    let dir = circle(&[]);
    let html = std::fs::read_to_string(dir.path().join("view.html")).unwrap();
    assert!(html.starts_with("<!DOCTYPE html>"));
    for needle in ["<canvas", "id=\"play\"", "id=\"errors\"", "\"frames\":"] {
        assert!(html.contains(needle), "view.html lacks {needle}");
    }
    // Nothing is loaded from anywhere: no URLs, no external scripts or styles.
    for forbidden in [
        "http:", "https:", "src=", "href=", "@import", "fetch(", "<link",
    ] {
        assert!(!html.contains(forbidden), "view.html contains {forbidden}");
    }
    assert!(html.len() < 2_000_000, "{} bytes", html.len());
}

// ---------------------------------------------------------------------------
// The page in a real browser.

const CHROMIUM: &str = "/usr/bin/chromium";
/// Colours the page draws with (view.html: `colors.link`, `colors.ideal`).
const LINK: [u8; 3] = [0x3c, 0x48, 0x58];
const IDEAL: [u8; 3] = [0xff, 0xaa, 0x3c];

/// The installed browser (`SYMDYN_CHROMIUM` if set, else [`CHROMIUM`]), or
/// `None` after printing why the test is skipped.
fn chromium(test: &str) -> Option<PathBuf> {
    let path =
        std::env::var_os("SYMDYN_CHROMIUM").map_or_else(|| PathBuf::from(CHROMIUM), PathBuf::from);
    if path.exists() {
        Some(path)
    } else {
        // Straight to stderr, not through `eprintln!`, which the test
        // harness captures: the message shows in a plain `cargo test`.
        let _ = writeln!(
            std::io::stderr(),
            "skipped: {test}: no browser at {} (install Debian's chromium, \
             `apt-get install chromium`, to run it)",
            path.display()
        );
        None
    }
}

/// Runs headless chromium on `page` with `mode` (`--screenshot=…` or
/// `--dump-dom`), a fresh profile and no network; kills it after 90 s.
fn run_chromium(browser: &Path, page: &Path, mode: &str) -> Output {
    let profile = tempfile::tempdir().unwrap();
    let logs = tempfile::tempdir().unwrap();
    let (stdout, stderr) = (logs.path().join("stdout"), logs.path().join("stderr"));
    let url = format!("file://{}", page.canonicalize().unwrap().display());
    let mut child = Command::new(browser)
        .args([
            "--headless",
            "--no-sandbox",
            "--disable-gpu",
            "--disable-quic",
            "--no-first-run",
            "--disable-background-networking",
            "--disable-component-update",
            "--disable-sync",
            "--hide-scrollbars",
            "--window-size=1000,700",
            "--virtual-time-budget=1000",
            "--enable-logging=stderr",
            "--v=0",
        ])
        .arg(format!("--user-data-dir={}", profile.path().display()))
        .arg(mode)
        .arg(url)
        .stdin(Stdio::null())
        // Files, not pipes: chromium logs a lot, and a full pipe would stall it.
        .stdout(std::fs::File::create(&stdout).unwrap())
        .stderr(std::fs::File::create(&stderr).unwrap())
        .spawn()
        .unwrap();
    let started = Instant::now();
    let status = loop {
        if let Some(status) = child.try_wait().unwrap() {
            break status;
        }
        if started.elapsed() > Duration::from_secs(90) {
            let _ = child.kill();
            let _ = child.wait();
            panic!("chromium did not finish within 90 s on {}", page.display());
        }
        std::thread::sleep(Duration::from_millis(50));
    };
    Output {
        status,
        stdout: std::fs::read(&stdout).unwrap(),
        stderr: std::fs::read(&stderr).unwrap(),
    }
}

/// What the browser showed and said about a page.
struct Rendered {
    /// Pixels of the link and of the ideal circle colour in the screenshot.
    link_pixels: usize,
    ideal_pixels: usize,
    /// Console messages (chromium logs them as `…:CONSOLE…`) and errors the
    /// page's own hook wrote into `<pre id="errors">` and the title.
    errors: Vec<String>,
    /// The canvas's `data-drawn` count (frames drawn), if any.
    drawn: Option<u32>,
}

impl Rendered {
    /// The canvas shows the arm (links 7 px wide, over a metre long, on a
    /// canvas of about 1000 × 650 px: thousands of pixels) and the circle.
    fn shows_the_arm(&self) -> bool {
        self.link_pixels > 1500 && self.ideal_pixels > 500
    }
}

fn render(browser: &Path, page: &Path) -> Rendered {
    let dir = tempfile::tempdir().unwrap();
    let png = dir.path().join("shot.png");
    let shot = run_chromium(browser, page, &format!("--screenshot={}", png.display()));
    assert!(
        png.exists(),
        "no screenshot: {}",
        String::from_utf8_lossy(&shot.stderr)
    );
    let (link_pixels, ideal_pixels) = count_colours(&png);
    let dom = run_chromium(browser, page, "--dump-dom");
    let dom_text = String::from_utf8_lossy(&dom.stdout).to_string();
    assert!(
        dom_text.contains("<canvas"),
        "no DOM dumped: {}",
        String::from_utf8_lossy(&dom.stderr)
    );
    let mut errors: Vec<String> = [&shot.stderr, &dom.stderr]
        .iter()
        .flat_map(|e| {
            String::from_utf8_lossy(e)
                .lines()
                .filter(|l| l.contains(":CONSOLE"))
                .map(str::to_string)
                .collect::<Vec<_>>()
        })
        .collect();
    if let Some(text) = element_text(&dom_text, "<pre id=\"errors\"", "</pre>")
        && !text.trim().is_empty()
    {
        errors.push(format!("page: {text}"));
    }
    if let Some(title) = element_text(&dom_text, "<title", "</title>")
        && title.starts_with("ERROR")
    {
        errors.push(format!("title: {title}"));
    }
    let drawn = dom_text.find("data-drawn=\"").and_then(|i| {
        let rest = &dom_text[i + 12..];
        rest[..rest.find('"')?].parse().ok()
    });
    Rendered {
        link_pixels,
        ideal_pixels,
        errors,
        drawn,
    }
}

/// The text between the end of the tag starting `open` and `close`.
fn element_text<'a>(dom: &'a str, open: &str, close: &str) -> Option<&'a str> {
    let start = dom.find(open)?;
    let body = start + dom[start..].find('>')? + 1;
    let end = body + dom[body..].find(close)?;
    Some(&dom[body..end])
}

/// Pixels within a small distance of [`LINK`] and of [`IDEAL`].
fn count_colours(png_path: &Path) -> (usize, usize) {
    let decoder = png::Decoder::new(std::fs::File::open(png_path).unwrap());
    let mut reader = decoder.read_info().unwrap();
    let mut buf = vec![0; reader.output_buffer_size()];
    let info = reader.next_frame(&mut buf).unwrap();
    assert_eq!(info.bit_depth, png::BitDepth::Eight);
    let channels = match info.color_type {
        png::ColorType::Rgb => 3,
        png::ColorType::Rgba => 4,
        other => panic!("unexpected screenshot colour type {other:?}"),
    };
    let near = |p: &[u8], c: [u8; 3]| {
        (0..3)
            .map(|i| (i32::from(p[i]) - i32::from(c[i])).pow(2))
            .sum::<i32>()
            < 12 * 12
    };
    let pixels = buf[..info.buffer_size()].chunks_exact(channels);
    pixels.fold((0, 0), |(l, i), p| {
        (
            l + usize::from(near(p, LINK)),
            i + usize::from(near(p, IDEAL)),
        )
    })
}

#[cfg_attr(
    debug_assertions,
    ignore = "release only: a 4 s closed-loop simulation"
)]
#[test]
fn view_html_renders_in_a_headless_browser() {
    let Some(browser) = chromium("view_html_renders_in_a_headless_browser") else {
        return;
    };
    let dir = circle(&[]);
    let page = dir.path().join("view.html");
    let r = render(&browser, &page);
    assert!(r.errors.is_empty(), "script errors: {:#?}", r.errors);
    assert!(r.drawn.is_some_and(|n| n >= 1), "canvas never drawn");
    println!(
        "{} link pixels, {} circle pixels",
        r.link_pixels, r.ideal_pixels
    );
    assert!(
        r.shows_the_arm(),
        "{} link pixels, {} circle pixels",
        r.link_pixels,
        r.ideal_pixels
    );
}

/// The checks above catch a broken page: a script error leaves the canvas
/// blank, the console and the page's error box report it.
#[cfg_attr(
    debug_assertions,
    ignore = "release only: a 4 s closed-loop simulation"
)]
#[test]
fn a_broken_view_html_is_caught() {
    let Some(browser) = chromium("a_broken_view_html_is_caught") else {
        return;
    };
    let dir = circle(&[]);
    let good = std::fs::read_to_string(dir.path().join("view.html")).unwrap();
    let broken = good.replacen(
        "const frames = data.frames;",
        "const frames = data.no_such_field;",
        1,
    );
    assert_ne!(broken, good, "the page's script changed; update this test");
    let page = dir.path().join("broken.html");
    std::fs::write(&page, broken).unwrap();
    let r = render(&browser, &page);
    assert!(
        r.errors.iter().any(|e| e.contains(":CONSOLE")),
        "{:#?}",
        r.errors
    );
    assert!(
        r.errors.iter().any(|e| e.starts_with("page: ")),
        "{:#?}",
        r.errors
    );
    assert_eq!(r.drawn, None);
    println!(
        "{} link pixels, {} circle pixels",
        r.link_pixels, r.ideal_pixels
    );
    assert!(!r.shows_the_arm());
}
