//! Statements run directly on a SQLite connection, in the calling thread.
//!
//! sqlx runs each SQLite connection on a thread of its own and hands every statement, and
//! every result row, across a channel; on this machine each hand-off costs about 0.1 ms of
//! CPU in thread wake-ups, more than the statement itself (docs/design.md, "A snapshot").
//! The ingest transaction therefore runs `BEGIN IMMEDIATE` … `COMMIT` here, synchronously,
//! through this small safe layer over the C API of the same SQLite library sqlx links
//! (`libsqlite3-sys`): on a database file's own writer connection ([`Connection`], which
//! keeps its prepared statements), or where there is none on a pooled connection locked
//! once ([`sqlx::sqlite::SqliteConnection::lock_handle`], one hand-off). Either has the
//! pool's settings (WAL, `synchronous`, `busy_timeout`, foreign keys).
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
#[derive(Debug, Clone)]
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

/// An open SQLite connection borrowed for the duration of a lock on it: a locked sqlx
/// handle ([`Db::of`]) or this process's own writer ([`Connection::db`]), which keeps its
/// prepared statements.
pub struct Db<'a> {
    raw: NonNull<ffi::sqlite3>,
    cache: Option<&'a mut StatementCache>,
    _lock: PhantomData<&'a mut ()>,
}

impl<'a> Db<'a> {
    /// The connection behind a locked sqlx handle: while the handle lives, sqlx's own
    /// thread makes no call on it. Statements are prepared per call and finalized after
    /// it (the connection is sqlx's, and outlives nothing of ours).
    pub fn of(handle: &'a mut sqlx::sqlite::LockedSqliteHandle<'_>) -> Db<'a> {
        Db {
            raw: handle.as_raw_handle().cast(),
            cache: None,
            _lock: PhantomData,
        }
    }

    /// Runs every statement of `sql` (separated by `;`) in order, binding `args` to their
    /// parameters in order (anonymous `?` placeholders), and returns the rows of all of
    /// them, in order.
    pub fn query(&mut self, sql: &str, args: &[Arg<'_>]) -> Result<Vec<Vec<Value>>, SqliteFailure> {
        let raw = self.raw;
        let mut rows = Vec::new();
        let mut args = args.iter();
        let prepared;
        let statements: &[Statement] = match self.cache.as_deref_mut() {
            Some(cache) => cache.get_or_prepare(raw, sql)?,
            None => {
                prepared = prepare_all(raw, sql, 0)?;
                &prepared
            }
        };
        for stmt in statements {
            let r = stmt.bind_from(&mut args).and_then(|()| stmt.run(&mut rows));
            // A kept statement must not hold its read snapshot or its place past the call.
            stmt.reset();
            r.map_err(|rc| failure(raw, rc))?;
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

/// The failure SQLite reports for the last call on `raw` that returned `code`.
fn failure(raw: NonNull<ffi::sqlite3>, code: c_int) -> SqliteFailure {
    // SAFETY: `raw` is an open connection; errmsg returns a NUL-terminated string owned by
    // SQLite, valid until the next call on it.
    let message = unsafe {
        let m = ffi::sqlite3_errmsg(raw.as_ptr());
        if m.is_null() {
            String::new()
        } else {
            CStr::from_ptr(m).to_string_lossy().into_owned()
        }
    };
    let extended = unsafe { ffi::sqlite3_extended_errcode(raw.as_ptr()) };
    SqliteFailure {
        code: if extended != 0 { extended } else { code },
        message,
    }
}

/// Prepares every statement of `sql`, in order (`flags`: `sqlite3_prepare_v3`'s).
fn prepare_all(
    raw: NonNull<ffi::sqlite3>,
    sql: &str,
    flags: std::ffi::c_uint,
) -> Result<Vec<Statement>, SqliteFailure> {
    let mut statements = Vec::new();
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
        // SAFETY: `rest` is valid for `len` bytes; SQLite reads at most that many and sets
        // `tail` within them.
        let rc = unsafe {
            ffi::sqlite3_prepare_v3(
                raw.as_ptr(),
                rest.as_ptr().cast(),
                len,
                flags,
                &mut stmt,
                &mut tail,
            )
        };
        if rc != ffi::SQLITE_OK {
            return Err(failure(raw, rc));
        }
        offset += if tail.is_null() {
            rest.len()
        } else {
            (tail as usize) - (rest.as_ptr() as usize)
        };
        // A null statement: only whitespace or a comment was left.
        if let Some(stmt) = NonNull::new(stmt) {
            statements.push(Statement { raw: stmt });
        }
    }
    Ok(statements)
}

/// The prepared statements of a [`Connection`], by their SQL text. The ingest
/// transaction's statements are few (their texts vary only with the number of rows per
/// statement), so parsing each once saves SQLite's prepare on every call; the cache is
/// emptied when it reaches [`StatementCache::KEPT`] texts.
#[derive(Default)]
pub struct StatementCache {
    map: std::collections::HashMap<String, Vec<Statement>>,
}

impl StatementCache {
    const KEPT: usize = 64;

    fn get_or_prepare(
        &mut self,
        raw: NonNull<ffi::sqlite3>,
        sql: &str,
    ) -> Result<&[Statement], SqliteFailure> {
        if !self.map.contains_key(sql) {
            let statements = prepare_all(raw, sql, ffi::SQLITE_PREPARE_PERSISTENT)?;
            if self.map.len() >= Self::KEPT {
                self.map.clear();
            }
            self.map.insert(sql.to_owned(), statements);
        }
        Ok(self.map.get(sql).map(Vec::as_slice).unwrap_or_default())
    }
}

/// A connection this module opened and owns, with its prepared statements: the SQLite
/// store's writer for the ingest transaction, so a snapshot needs neither a pooled
/// connection nor a hand-off to sqlx's connection thread. It is used under a mutex, from
/// whichever thread holds it.
pub struct Connection {
    raw: NonNull<ffi::sqlite3>,
    cache: StatementCache,
}

// SAFETY: opened with SQLITE_OPEN_NOMUTEX (SQLite's multi-thread mode): a connection may
// be used from any thread as long as no two use it at once, which `&mut self` on every
// use guarantees. Its statements are only reached through it.
unsafe impl Send for Connection {}

impl std::fmt::Debug for Connection {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Connection")
            .field("statements", &self.cache.map.len())
            .finish()
    }
}

impl Connection {
    /// Opens the existing database file at `path` for reading and writing with the
    /// pool's settings: extended result codes, foreign keys, `synchronous` (`FULL` or
    /// `NORMAL`; the file is already in WAL mode, which persists), `busy_timeout`.
    pub fn open(
        path: &std::path::Path,
        busy_timeout: std::time::Duration,
        synchronous: &'static str,
    ) -> Result<Connection, SqliteFailure> {
        use std::os::unix::ffi::OsStrExt;
        let c_path =
            std::ffi::CString::new(path.as_os_str().as_bytes()).map_err(|_| SqliteFailure {
                code: ffi::SQLITE_CANTOPEN,
                message: "the database path holds a NUL byte".into(),
            })?;
        let mut raw: *mut ffi::sqlite3 = ptr::null_mut();
        // SAFETY: `c_path` is NUL-terminated; a null VFS name picks the default.
        let rc = unsafe {
            ffi::sqlite3_open_v2(
                c_path.as_ptr(),
                &mut raw,
                ffi::SQLITE_OPEN_READWRITE | ffi::SQLITE_OPEN_NOMUTEX,
                ptr::null(),
            )
        };
        let Some(raw) = NonNull::new(raw) else {
            return Err(SqliteFailure {
                code: ffi::SQLITE_NOMEM,
                message: "could not allocate a connection".into(),
            });
        };
        // From here `conn` closes the handle on every return, also a failed open's.
        let conn = Connection {
            raw,
            cache: StatementCache::default(),
        };
        if rc != ffi::SQLITE_OK {
            return Err(failure(raw, rc));
        }
        let ms = c_int::try_from(busy_timeout.as_millis()).unwrap_or(c_int::MAX);
        // SAFETY: `raw` is an open connection.
        unsafe {
            ffi::sqlite3_extended_result_codes(raw.as_ptr(), 1);
            ffi::sqlite3_busy_timeout(raw.as_ptr(), ms);
        }
        let mut db = Db {
            raw,
            cache: None,
            _lock: PhantomData,
        };
        db.execute(&format!(
            "PRAGMA foreign_keys = ON; PRAGMA synchronous = {synchronous}"
        ))?;
        let mode = db.query("PRAGMA journal_mode", &[])?;
        if mode != vec![vec![Value::Text("wal".into())]] {
            return Err(SqliteFailure {
                code: ffi::SQLITE_MISUSE,
                message: format!("the database is not in WAL mode ({mode:?})"),
            });
        }
        Ok(conn)
    }

    /// The connection, with its statement cache, for the duration of the borrow.
    pub fn db(&mut self) -> Db<'_> {
        Db {
            raw: self.raw,
            cache: Some(&mut self.cache),
            _lock: PhantomData,
        }
    }
}

impl Drop for Connection {
    fn drop(&mut self) {
        // Statements first: a connection with unfinalized statements does not close.
        self.cache.map.clear();
        // SAFETY: `raw` is open and nothing else refers to it any more.
        unsafe {
            ffi::sqlite3_close(self.raw.as_ptr());
        }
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
    /// Back to the start, bindings kept (every call binds every parameter again).
    fn reset(&self) {
        // SAFETY: `raw` is a live statement. The result repeats the last step's error,
        // which the caller already has.
        unsafe {
            ffi::sqlite3_reset(self.raw.as_ptr());
        }
    }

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
/// on the pooled connection). Begun inside a transaction (a group of ingest transactions,
/// `super::ingest_group`), it is a savepoint of it instead: `commit` releases it into the
/// enclosing transaction, and a drop rolls back its own writes only.
pub struct WriteTx<'d, 'a> {
    db: &'d mut Db<'a>,
    open: bool,
    nested: bool,
}

// The savepoint of a nested [`WriteTx`] (one level deep).
const SAVEPOINT: &str = "SAVEPOINT spat_write";
const RELEASE: &str = "RELEASE spat_write";
const ROLLBACK_TO: &str = "ROLLBACK TO spat_write";

impl<'d, 'a> WriteTx<'d, 'a> {
    pub fn begin(db: &'d mut Db<'a>) -> Result<WriteTx<'d, 'a>, SqliteFailure> {
        let nested = db.in_transaction();
        if nested {
            db.execute(SAVEPOINT)?;
        } else {
            db.execute("BEGIN IMMEDIATE")?;
        }
        Ok(WriteTx {
            db,
            open: true,
            nested,
        })
    }

    pub fn db(&mut self) -> &mut Db<'a> {
        self.db
    }

    pub fn commit(mut self) -> Result<(), SqliteFailure> {
        if self.nested {
            let r = self.db.execute(RELEASE);
            self.open = r.is_err();
            return r;
        }
        let r = self.db.execute("COMMIT");
        // A failed COMMIT may leave the transaction open; Drop rolls it back then.
        self.open = self.db.in_transaction();
        r
    }
}

impl Drop for WriteTx<'_, '_> {
    fn drop(&mut self) {
        if !self.open || !self.db.in_transaction() {
            // Nothing to undo, or SQLite already rolled the whole transaction back (after
            // some I/O errors it does); the enclosing group sees that.
            return;
        }
        if self.nested {
            let _ = self.db.execute(ROLLBACK_TO);
            let _ = self.db.execute(RELEASE);
        } else {
            let _ = self.db.execute("ROLLBACK");
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use sqlx::Connection as _;
    use std::str::FromStr;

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

    /// Inside a transaction a `WriteTx` is a savepoint: committed, its writes join the
    /// enclosing transaction; dropped, only its own writes are undone; a failed statement
    /// in it leaves the enclosing transaction open. Nothing is stored until the outer commit.
    #[tokio::test]
    async fn a_nested_transaction_is_a_savepoint_of_the_group() {
        let mut c = conn().await;
        let mut h = c.lock_handle().await.unwrap();
        let mut db = Db::of(&mut h);
        db.execute("CREATE TABLE t (v INTEGER UNIQUE)").unwrap();
        db.execute("INSERT INTO t VALUES (0)").unwrap();
        {
            let mut group = WriteTx::begin(&mut db).unwrap();
            {
                let mut one = WriteTx::begin(group.db()).unwrap();
                one.db().execute("INSERT INTO t VALUES (1)").unwrap();
                one.commit().unwrap();
            }
            {
                let mut two = WriteTx::begin(group.db()).unwrap();
                two.db().execute("INSERT INTO t VALUES (2)").unwrap();
                let dup = two.db().execute("INSERT INTO t VALUES (0)").unwrap_err();
                assert!(dup.is_unique_violation(), "{dup}");
                // Dropped without commit: its 2 goes, the 1 before it stays.
            }
            assert!(group.db().in_transaction());
            {
                let mut three = WriteTx::begin(group.db()).unwrap();
                three.db().execute("INSERT INTO t VALUES (3)").unwrap();
                three.commit().unwrap();
            }
            group.commit().unwrap();
        }
        assert!(!db.in_transaction());
        let rows = db.query("SELECT v FROM t ORDER BY v", &[]).unwrap();
        let v: Vec<_> = rows.into_iter().map(|r| r[0].clone()).collect();
        assert_eq!(v, vec![Value::Int(0), Value::Int(1), Value::Int(3)]);
        // A group dropped without its commit keeps nothing of its members.
        {
            let mut group = WriteTx::begin(&mut db).unwrap();
            let mut one = WriteTx::begin(group.db()).unwrap();
            one.db().execute("INSERT INTO t VALUES (4)").unwrap();
            one.commit().unwrap();
        }
        assert_eq!(
            db.query("SELECT count(*) FROM t", &[]).unwrap(),
            vec![vec![Value::Int(3)]]
        );
    }

    #[tokio::test]
    async fn an_owned_connection_keeps_its_statements_and_sees_other_writers() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("w.db");
        let url = format!("sqlite://{}?mode=rwc", path.display());
        let opts = sqlx::sqlite::SqliteConnectOptions::from_str(&url)
            .unwrap()
            .journal_mode(sqlx::sqlite::SqliteJournalMode::Wal);
        let mut other = sqlx::sqlite::SqliteConnection::connect_with(&opts)
            .await
            .unwrap();
        sqlx::query("CREATE TABLE t (v INTEGER UNIQUE)")
            .execute(&mut other)
            .await
            .unwrap();

        let mut w = Connection::open(&path, std::time::Duration::from_secs(1), "FULL").unwrap();
        let count = "SELECT count(*) FROM t; SELECT ? + 1";
        for round in 0..3 {
            {
                let mut db = w.db();
                let mut tx = WriteTx::begin(&mut db).unwrap();
                tx.db()
                    .query("INSERT INTO t (v) VALUES (?)", &[Arg::Int(round)])
                    .unwrap();
                // A failed statement leaves its kept statement usable.
                let dup = tx
                    .db()
                    .query("INSERT INTO t (v) VALUES (?)", &[Arg::Int(round)])
                    .unwrap_err();
                assert!(dup.is_unique_violation(), "{dup}");
                tx.commit().unwrap();
            }
            // A write by another connection between two runs of a kept SELECT is seen:
            // the statement holds no read snapshot between calls.
            sqlx::query("INSERT INTO t (v) VALUES (?)")
                .bind(100 + round)
                .execute(&mut other)
                .await
                .unwrap();
            let rows = w.db().query(count, &[Arg::Int(round)]).unwrap();
            assert_eq!(
                rows,
                vec![
                    vec![Value::Int(2 * (round + 1))],
                    vec![Value::Int(round + 1)]
                ]
            );
        }
        // BEGIN IMMEDIATE, COMMIT, the two statements of `count`'s text, the INSERT.
        assert_eq!(w.cache.map.len(), 4, "{:?}", w.cache.map.keys());
        assert!(w.db().query("SELECT ?", &[]).is_err());
        // A kept statement that failed on its binds runs again afterwards.
        assert_eq!(
            w.db().query("SELECT ?", &[Arg::Int(7)]).unwrap(),
            vec![vec![Value::Int(7)]]
        );
        drop(w);
        let mut normal = Connection::open(&path, std::time::Duration::ZERO, "NORMAL").unwrap();
        assert_eq!(
            normal.db().query("PRAGMA synchronous", &[]).unwrap(),
            vec![vec![Value::Int(1)]]
        );
        drop(normal);
        // The writers closed cleanly: the file is not locked.
        sqlx::query("INSERT INTO t (v) VALUES (1000)")
            .execute(&mut other)
            .await
            .unwrap();
    }

    #[test]
    fn an_owned_connection_refuses_a_missing_file_and_a_non_wal_database() {
        let dir = tempfile::tempdir().unwrap();
        let missing = Connection::open(
            &dir.path().join("none.db"),
            std::time::Duration::ZERO,
            "FULL",
        );
        assert!(missing.is_err());
        let path = dir.path().join("rollback.db");
        std::fs::write(&path, b"").unwrap();
        let e = Connection::open(&path, std::time::Duration::ZERO, "FULL").unwrap_err();
        assert!(e.message.contains("WAL"), "{e}");
    }
}
