//! The web pages under `static/`, embedded in the binary so `spat serve` needs no files.

use axum::Router;
use axum::http::{HeaderValue, StatusCode, header};
use axum::response::{IntoResponse, Response};
use axum::routing::get;

/// One embedded file: URL path, content type, bytes.
struct Asset {
    path: &'static str,
    content_type: &'static str,
    body: &'static [u8],
}

const HTML: &str = "text/html; charset=utf-8";
const JS: &str = "text/javascript; charset=utf-8";
const CSS: &str = "text/css; charset=utf-8";
const SVG: &str = "image/svg+xml";
const CSP: &str = "default-src 'self'; script-src 'self'; style-src 'self' 'unsafe-inline'; img-src 'self' data:; connect-src 'self'; object-src 'none'; base-uri 'none'; form-action 'self'; frame-ancestors 'none'";

macro_rules! asset {
    ($path:expr, $ct:expr, $file:expr) => {
        Asset {
            path: $path,
            content_type: $ct,
            body: include_bytes!(concat!("../static/", $file)),
        }
    };
}

const ASSETS: &[Asset] = &[
    asset!("/", HTML, "index.html"),
    asset!("/crowd", HTML, "crowd.html"),
    asset!("/dashboard", HTML, "dashboard.html"),
    asset!("/dashboard/task", HTML, "task.html"),
    asset!("/dashboard/environment", HTML, "environment.html"),
    asset!("/static/style.css", CSS, "style.css"),
    asset!("/static/favicon.svg", SVG, "favicon.svg"),
    asset!("/favicon.ico", SVG, "favicon.svg"),
    asset!("/static/common.js", JS, "common.js"),
    asset!("/static/charts.js", JS, "charts.js"),
    asset!("/static/auth.js", JS, "auth.js"),
    asset!("/static/live.js", JS, "live.js"),
    asset!("/static/crowd-map.js", JS, "crowd-map.js"),
    asset!("/static/crowd.js", JS, "crowd.js"),
    asset!("/static/dashboard.js", JS, "dashboard.js"),
    asset!("/static/task.js", JS, "task.js"),
    asset!("/static/environment.js", JS, "environment.js"),
];

fn serve(asset: &'static Asset) -> Response {
    let mut res = (StatusCode::OK, asset.body).into_response();
    res.headers_mut().insert(
        header::CONTENT_TYPE,
        HeaderValue::from_static(asset.content_type),
    );
    res.headers_mut()
        .insert(header::CACHE_CONTROL, HeaderValue::from_static("no-cache"));
    res.headers_mut().insert(
        header::X_CONTENT_TYPE_OPTIONS,
        HeaderValue::from_static("nosniff"),
    );
    // Scripts only from this server (no inline script, no CDN); the charts set inline
    // styles (colours, sizes), hence 'unsafe-inline' for styles only.
    res.headers_mut().insert(
        header::CONTENT_SECURITY_POLICY,
        HeaderValue::from_static(CSP),
    );
    res
}

/// Routes for every embedded page and asset.
pub fn router<S: Clone + Send + Sync + 'static>() -> Router<S> {
    // Every embedded file is served with `nosniff` and a no-cache policy so a new binary
    // never serves a stale page.
    let mut r = Router::new();
    for a in ASSETS {
        r = r.route(a.path, get(move || async move { serve(a) }));
    }
    r
}

#[cfg(test)]
mod tests {
    use super::ASSETS;

    #[test]
    fn every_asset_path_is_unique_and_non_empty() {
        let mut seen = std::collections::HashSet::new();
        for a in ASSETS {
            assert!(seen.insert(a.path), "duplicate route {}", a.path);
            assert!(!a.body.is_empty(), "{} is empty", a.path);
        }
    }

    #[test]
    fn pages_reference_only_embedded_assets() {
        // Every /static/... URL a page or script names must be served, or the page breaks
        // offline (no CDN).
        let served: std::collections::HashSet<&str> = ASSETS.iter().map(|a| a.path).collect();
        for a in ASSETS {
            let text = std::str::from_utf8(a.body).expect("assets are UTF-8");
            for (i, _) in text.match_indices("/static/") {
                let rest = &text[i..];
                let end = rest
                    .find(|c: char| c == '"' || c == '\'' || c == ')' || c.is_whitespace())
                    .unwrap_or(rest.len());
                let url = &rest[..end];
                assert!(
                    served.contains(url),
                    "{} names {url}, which is not embedded",
                    a.path
                );
            }
            assert!(!text.contains("https://cdn"), "{} loads from a CDN", a.path);
        }
    }
}
