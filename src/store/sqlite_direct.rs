//! Statements run directly on a SQLite connection, in the calling thread.
//!
//! sqlx runs each SQLite connection on a thread of its own and hands every statement, and
//! every result row, across a channel; on this machine each hand-off costs about 0.1 ms of
//! CPU in thread wake-ups, more than the statement itself (docs/design.md, "Ingest
//! path"). The ingest transaction therefore locks a pooled connection once
//! ([`sqlx::sqlite::SqliteConnection::lock_handle`], one hand-off) and runs `BEGIN
//! IMMEDIATE` … `COMMIT` here, synchronously, through this small safe layer over the C
//! API of the same SQLite library sqlx links (`libsqlite3-sys`). The connection keeps the
//! pool's settings (WAL, `synchronous = FULL`, `busy_timeout`, foreign keys).
//!
//! Everything `unsafe` in the store is in this module.

use super::StoreError;
use libsqlite3_sys as ffi;
use std::ffi::{CStr, c_char, c_int};
use std::marker::PhantomData;
use std::ptr::{self, NonNull};

/// A bind value.
#[derive(Debug, Clone, Copy)]
pub enum Arg<'a> {
    Int(i64),
    Text(&'a str),
    /// `Some` binds text, `None` binds NULL.
    OptText(Option<&'a str>),
}

/// A column value of a result row.
#[derive(Debug, Clone, PartialEq)]
pub enum Value {
    Null,
    Int(i64),
    Real(f64),
    Text(String),
}

impl Value {
    pub fn int(&self) -> Result<i64, StoreError> {
        match self {
            Value::Int(i) => Ok(*i),
            other => Err(unexpected(other, "an integer")),
        }
    }

    pub fn text(self) -> Result<String, StoreError> {
        match self {
            Value::Text(s) => Ok(s),
            other => Err(unexpected(&other, "text")),
        }
    }

    pub fn opt_text(self) -> Result<Option<String>, StoreError> {
        match self {
            Value::Null => Ok(None),
            Value::Text(s) => Ok(Some(s)),
            other => Err(unexpected(&other, "text or NULL")),
        }
    }
}

fn unexpected(v: &Value, wanted: &str) -> StoreError {
    StoreError::Internal {
        what: format!("a stored column is {v:?}, not {wanted}"),
        source: None,
    }
}

/// What a failed call reports: SQLite's extended result code and message.
#[derive(Debug)]
pub struct SqliteFailure {
    pub code: c_int,
    pub message: String,
}

impl std::fmt::Display for SqliteFailure {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "sqlite error {}: {}", self.code, self.message)
    }
}

impl std::error::Error for SqliteFailure {}

impl SqliteFailure {
    /// A UNIQUE or PRIMARY KEY constraint failed.
    pub fn is_unique_violation(&self) -> bool {
        matches!(
            self.code,
            ffi::SQLITE_CONSTRAINT_UNIQUE | ffi::SQLITE_CONSTRAINT_PRIMARYKEY
        )
    }

    /// The classified store error: busy, locked, read-only or unopenable databases are
    /// unavailable (as `StoreError::from(sqlx::Error)` classifies them); a foreign-key
    /// failure is invalid input; anything else is internal.
    pub fn into_store_error(self) -> StoreError {
        match self.code & 0xff {
            ffi::SQLITE_BUSY | ffi::SQLITE_LOCKED | ffi::SQLITE_READONLY | ffi::SQLITE_CANTOPEN => {
                StoreError::Unavailable(sqlx::Error::Io(std::io::Error::other(self)))
            }
            _ if self.code == ffi::SQLITE_CONSTRAINT_FOREIGNKEY => {
                StoreError::Invalid("a referenced record does not exist".into())
            }
            _ => StoreError::Internal {
                what: "unexpected database error".into(),
                source: Some(Box::new(self)),
            },
        }
    }
}

/// An open SQLite connection borrowed for the duration of a lock on it.
pub struct Db<'a> {
    raw: NonNull<ffi::sqlite3>,
    _lock: PhantomData<&'a mut ()>,
}

impl<'a> Db<'a> {
    /// The connection behind a locked sqlx handle: while the handle lives, sqlx's own
    /// thread makes no call on it.
    pub fn of(handle: &'a mut sqlx::sqlite::LockedSqliteHandle<'_>) -> Db<'a> {
        Db {
            raw: handle.as_raw_handle().cast(),
            _lock: PhantomData,
        }
    }

    fn failure(&self, code: c_int) -> SqliteFailure {
        // SAFETY: `raw` is an open connection (see `Db::of`); errmsg returns a
        // NUL-terminated string owned by SQLite, valid until the next call on it.
        let message = unsafe {
            let m = ffi::sqlite3_errmsg(self.raw.as_ptr());
            if m.is_null() {
                String::new()
            } else {
                CStr::from_ptr(m).to_string_lossy().into_owned()
            }
        };
        let extended = unsafe { ffi::sqlite3_extended_errcode(self.raw.as_ptr()) };
        SqliteFailure {
            code: if extended != 0 { extended } else { code },
            message,
        }
    }

    /// Runs every statement of `sql` (separated by `;`) in order, binding `args` to their
    /// parameters in order (anonymous `?` placeholders), and returns the rows of all of
    /// them, in order.
    pub fn query(&mut self, sql: &str, args: &[Arg<'_>]) -> Result<Vec<Vec<Value>>, SqliteFailure> {
        let mut rows = Vec::new();
        let mut args = args.iter();
        let bytes = sql.as_bytes();
        let mut offset = 0usize;
        while offset < bytes.len() {
            let rest = &bytes[offset..];
            let mut stmt: *mut ffi::sqlite3_stmt = ptr::null_mut();
            let mut tail: *const c_char = ptr::null();
            let len = c_int::try_from(rest.len()).map_err(|_| SqliteFailure {
                code: ffi::SQLITE_TOOBIG,
                message: "statement text too long".into(),
            })?;
            // SAFETY: `rest` is valid for `len` bytes; SQLite reads at most that many and
            // sets `tail` within them.
            let rc = unsafe {
                ffi::sqlite3_prepare_v2(
                    self.raw.as_ptr(),
                    rest.as_ptr().cast(),
                    len,
                    &mut stmt,
                    &mut tail,
                )
            };
            if rc != ffi::SQLITE_OK {
                return Err(self.failure(rc));
            }
            offset += if tail.is_null() {
                rest.len()
            } else {
                (tail as usize) - (rest.as_ptr() as usize)
            };
            let Some(stmt) = NonNull::new(stmt) else {
                // Only whitespace or a comment was left.
                continue;
            };
            let stmt = Statement { raw: stmt };
            stmt.bind_from(&mut args).map_err(|rc| self.failure(rc))?;
            stmt.run(&mut rows).map_err(|rc| self.failure(rc))?;
        }
        if args.next().is_some() {
            return Err(SqliteFailure {
                code: ffi::SQLITE_RANGE,
                message: "more values than parameters".into(),
            });
        }
        Ok(rows)
    }

    /// Runs statements that return nothing and take no parameters.
    pub fn execute(&mut self, sql: &str) -> Result<(), SqliteFailure> {
        self.query(sql, &[]).map(|_| ())
    }

    /// Whether a transaction is open (SQLite is not in autocommit mode).
    pub fn in_transaction(&self) -> bool {
        // SAFETY: `raw` is an open connection.
        unsafe { ffi::sqlite3_get_autocommit(self.raw.as_ptr()) == 0 }
    }
}

/// A prepared statement, finalized when dropped.
struct Statement {
    raw: NonNull<ffi::sqlite3_stmt>,
}

impl Drop for Statement {
    fn drop(&mut self) {
        // SAFETY: `raw` came from a successful prepare and is finalized exactly once.
        unsafe {
            ffi::sqlite3_finalize(self.raw.as_ptr());
        }
    }
}

impl Statement {
    fn bind_from<'x>(&self, args: &mut impl Iterator<Item = &'x Arg<'x>>) -> Result<(), c_int> {
        let p = self.raw.as_ptr();
        // SAFETY: `p` is a live statement; indices are 1..=count; text is copied by SQLite
        // (SQLITE_TRANSIENT) before the call returns.
        unsafe {
            let count = ffi::sqlite3_bind_parameter_count(p);
            for i in 1..=count {
                let Some(arg) = args.next() else {
                    return Err(ffi::SQLITE_RANGE);
                };
                let rc = match *arg {
                    Arg::Int(v) => ffi::sqlite3_bind_int64(p, i, v),
                    Arg::Text(s) | Arg::OptText(Some(s)) => {
                        let n = c_int::try_from(s.len()).map_err(|_| ffi::SQLITE_TOOBIG)?;
                        ffi::sqlite3_bind_text(p, i, s.as_ptr().cast(), n, ffi::SQLITE_TRANSIENT())
                    }
                    Arg::OptText(None) => ffi::sqlite3_bind_null(p, i),
                };
                if rc != ffi::SQLITE_OK {
                    return Err(rc);
                }
            }
        }
        Ok(())
    }

    fn run(&self, rows: &mut Vec<Vec<Value>>) -> Result<(), c_int> {
        let p = self.raw.as_ptr();
        loop {
            // SAFETY: `p` is a live statement with every parameter bound.
            let rc = unsafe { ffi::sqlite3_step(p) };
            match rc {
                ffi::SQLITE_DONE => return Ok(()),
                ffi::SQLITE_ROW => rows.push(self.row()),
                _ => return Err(rc),
            }
        }
    }

    fn row(&self) -> Vec<Value> {
        let p = self.raw.as_ptr();
        // SAFETY: called right after SQLITE_ROW; column indices are below the count; a
        // text pointer is valid for `bytes` bytes until the next step.
        unsafe {
            let n = ffi::sqlite3_column_count(p);
            (0..n)
                .map(|i| match ffi::sqlite3_column_type(p, i) {
                    ffi::SQLITE_INTEGER => Value::Int(ffi::sqlite3_column_int64(p, i)),
                    ffi::SQLITE_FLOAT => Value::Real(ffi::sqlite3_column_double(p, i)),
                    ffi::SQLITE_NULL => Value::Null,
                    _ => {
                        let t = ffi::sqlite3_column_text(p, i);
                        let len = ffi::sqlite3_column_bytes(p, i) as usize;
                        if t.is_null() {
                            Value::Text(String::new())
                        } else {
                            let b = std::slice::from_raw_parts(t, len);
                            Value::Text(match std::str::from_utf8(b) {
                                Ok(s) => s.to_owned(),
                                Err(_) => String::from_utf8_lossy(b).into_owned(),
                            })
                        }
                    }
                })
                .collect()
        }
    }
}

/// A write transaction (`BEGIN IMMEDIATE`): committed by [`WriteTx::commit`], rolled back
/// when dropped otherwise (an error or a panic between the two leaves no transaction open
/// on the pooled connection).
pub struct WriteTx<'d, 'a> {
    db: &'d mut Db<'a>,
    open: bool,
}

impl<'d, 'a> WriteTx<'d, 'a> {
    pub fn begin(db: &'d mut Db<'a>) -> Result<WriteTx<'d, 'a>, SqliteFailure> {
        db.execute("BEGIN IMMEDIATE")?;
        Ok(WriteTx { db, open: true })
    }

    pub fn db(&mut self) -> &mut Db<'a> {
        self.db
    }

    pub fn commit(mut self) -> Result<(), SqliteFailure> {
        let r = self.db.execute("COMMIT");
        // A failed COMMIT may leave the transaction open; Drop rolls it back then.
        self.open = self.db.in_transaction();
        r
    }
}

impl Drop for WriteTx<'_, '_> {
    fn drop(&mut self) {
        if self.open && self.db.in_transaction() {
            let _ = self.db.execute("ROLLBACK");
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use sqlx::Connection;

    async fn conn() -> sqlx::sqlite::SqliteConnection {
        sqlx::sqlite::SqliteConnection::connect("sqlite::memory:")
            .await
            .unwrap()
    }

    #[tokio::test]
    async fn statements_binds_and_rows() {
        let mut c = conn().await;
        let mut h = c.lock_handle().await.unwrap();
        let mut db = Db::of(&mut h);
        db.execute("CREATE TABLE t (id INTEGER PRIMARY KEY, name TEXT UNIQUE, note TEXT)")
            .unwrap();
        let rows = db
            .query(
                "INSERT INTO t (name, note) VALUES (?, ?), (?, ?) RETURNING id; \
                 SELECT name, note, 1.5 FROM t ORDER BY id",
                &[
                    Arg::Text("a'b"),
                    Arg::OptText(None),
                    Arg::Text("ü"),
                    Arg::OptText(Some("x")),
                ],
            )
            .unwrap();
        assert_eq!(rows.len(), 4);
        assert_eq!(rows[0], vec![Value::Int(1)]);
        assert_eq!(rows[1], vec![Value::Int(2)]);
        assert_eq!(
            rows[2],
            vec![Value::Text("a'b".into()), Value::Null, Value::Real(1.5)]
        );
        assert_eq!(rows[3][0], Value::Text("ü".into()));
        let dup = db
            .query("INSERT INTO t (name) VALUES (?)", &[Arg::Text("ü")])
            .unwrap_err();
        assert!(dup.is_unique_violation(), "{dup}");
        // Too few and too many values are refused, not bound as NULL or ignored.
        assert!(db.query("SELECT ?", &[]).is_err());
        assert!(db.query("SELECT 1", &[Arg::Int(1)]).is_err());
        assert!(db.query("SELEC nonsense", &[]).is_err());
    }

    #[tokio::test]
    async fn a_dropped_transaction_rolls_back() {
        let mut c = conn().await;
        let mut h = c.lock_handle().await.unwrap();
        let mut db = Db::of(&mut h);
        db.execute("CREATE TABLE t (v INTEGER)").unwrap();
        {
            let mut tx = WriteTx::begin(&mut db).unwrap();
            tx.db().execute("INSERT INTO t VALUES (1)").unwrap();
        }
        assert!(!db.in_transaction());
        {
            let mut tx = WriteTx::begin(&mut db).unwrap();
            tx.db().execute("INSERT INTO t VALUES (2)").unwrap();
            tx.commit().unwrap();
        }
        let rows = db.query("SELECT v FROM t", &[]).unwrap();
        assert_eq!(rows, vec![vec![Value::Int(2)]]);
    }
}
