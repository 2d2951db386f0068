//! Compressed responses (thesis Ch. 3 measures what compressing large messages saves):
//! zstd, brotli or gzip as the client's `Accept-Encoding` prefers, for bodies of at least
//! [`MIN_SIZE`] bytes; smaller answers stay plain, where compressing costs more than it
//! saves. Event streams are left alone so each event reaches the client as it happens.

use tower_http::compression::predicate::{NotForContentType, Predicate, SizeAbove};
use tower_http::compression::{CompressionLayer, CompressionLevel};

/// Bodies smaller than this (bytes) are sent uncompressed.
pub const MIN_SIZE: u64 = 1024;

/// The compression layer of the HTTP API.
pub fn compression_layer() -> CompressionLayer<impl Predicate> {
    let predicate = SizeAbove::new(MIN_SIZE)
        .and(NotForContentType::GRPC)
        .and(NotForContentType::IMAGES)
        .and(NotForContentType::SSE);
    CompressionLayer::new()
        .gzip(true)
        .br(true)
        .zstd(true)
        .quality(CompressionLevel::Default)
        .compress_when(predicate)
}
