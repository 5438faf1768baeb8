#!/usr/bin/env python3
"""Makes the damaged-capture corpus from a valid capture.

Each file in damaged/ is one way a capture can be broken (cut short, bit rot, another program's
file, a newer format, rows that contradict each other); manifest.json maps each file to a
fragment of the error `conescope replay` must print for it (with exit code 2). The CLI tests
check every file, and the fuzz target starts from this corpus.

Usage: make_damaged.py VALID.capture OUT_DIR   (the committed corpus came from small-valid.capture)
"""
import json
import os
import shutil
import sqlite3
import sys


def main():
    valid, out = sys.argv[1], sys.argv[2]
    os.makedirs(out, exist_ok=True)
    data = open(valid, "rb").read()
    page = int.from_bytes(data[16:18], "big")
    manifest = {}

    def raw(name, content, expect):
        with open(os.path.join(out, name), "wb") as f:
            f.write(content)
        manifest[name] = expect

    def edited(name, sql, expect, params=()):
        path = os.path.join(out, name)
        shutil.copyfile(valid, path)
        db = sqlite3.connect(path)
        db.execute(sql, params)
        db.commit()
        db.close()
        manifest[name] = expect

    raw("empty.capture", b"", "the file is empty")
    raw("text.capture", b"frame,pass,ms\n0,gbuffer,1.0\n", "not an SQLite database")
    raw("png.capture", b"\x89PNG\r\n\x1a\n" + bytes(200), "not an SQLite database")
    raw("truncated-in-header.capture", data[:60], "less than the 100-byte SQLite header")
    raw("truncated-mid-page.capture", data[: len(data) // 2 + 123], "not a whole number of")
    raw("truncated-whole-pages.capture", data[: 3 * page], "truncated capture: the header says")
    bad_page_size = bytearray(data)
    bad_page_size[16:18] = (3000).to_bytes(2, "big")
    raw("bad-page-size.capture", bytes(bad_page_size), "invalid page size")
    # Garbage over the b-tree pages of the tables (every page but the first).
    smashed = bytearray(data)
    for i in range(page + 8, len(data), 97):
        smashed[i] = (smashed[i] * 31 + 7) & 0xFF
    raw("smashed-pages.capture", bytes(smashed), "damaged capture")

    edited("wrong-version.capture", "PRAGMA user_version = 99", "capture format version 99")
    edited("old-version.capture", "PRAGMA user_version = 0", "capture format version 0")
    foreign = os.path.join(out, "foreign-sqlite.capture")
    if os.path.exists(foreign):
        os.remove(foreign)
    db = sqlite3.connect(foreign)
    db.execute("CREATE TABLE notes (id INTEGER PRIMARY KEY, text TEXT)")
    db.execute("INSERT INTO notes (text) VALUES ('not a capture')")
    db.commit()
    db.close()
    manifest["foreign-sqlite.capture"] = "not a ConeScope capture"
    edited("missing-table.capture", "DROP TABLE output", "no such table: output")
    edited("empty-capture-table.capture", "DELETE FROM capture", "the capture table is empty")
    edited("frame-gap.capture", "DELETE FROM frame WHERE frame = 0", "frame 0 is missing")
    edited("bad-camera-json.capture", "UPDATE frame SET camera_json = '{\"eye\": [1, 2' WHERE frame = 1", "frame 1:")
    edited("bad-fov.capture", "UPDATE frame SET camera_json = json_set(camera_json, '$.fov_y_deg', 0) WHERE frame = 0",
           "fov_y_deg")
    edited("bad-size.capture", "UPDATE capture SET width = -5", "image size -5x27 is out of range")
    edited("bad-params.capture", "UPDATE capture SET params_json = '[1, 2]'", "params_json must be a JSON object")
    edited("scene-hash-mismatch.capture", "UPDATE capture SET scene_blob = zeroblob(64)", "embedded scene's hash")
    edited("scene-blob-damaged.capture",
           "UPDATE capture SET scene_blob = substr(scene_blob, 1, 40)", "embedded scene is truncated",
           )
    edited("image-blob-short.capture", "UPDATE image SET data = substr(data, 1, 100) WHERE frame = 1",
           "100 bytes of data")
    edited("image-bad-encoding.capture", "UPDATE image SET encoding = 'f64' WHERE frame = 0", "unknown encoding 'f64'")
    edited("timing-negative.capture", "UPDATE pass_timing SET gpu_ms = -1 WHERE frame = 0 AND pass_index = 0",
           "timing is not a duration")
    edited("bad-hash.capture", "UPDATE output SET hash = 'xyz' WHERE frame = 0", "bad size or hash")
    edited("orphan-output.capture", "UPDATE output SET frame = 7 WHERE frame = 1 AND name = 'final'",
           "output names frame 7")
    fix_scene_hash(os.path.join(out, "scene-blob-damaged.capture"))

    with open(os.path.join(out, "manifest.json"), "w") as f:
        json.dump(manifest, f, indent=2, sort_keys=True)
        f.write("\n")


def fix_scene_hash(path):
    """Gives a cut-short scene blob its matching hash, so the reader gets as far as decoding it."""
    db = sqlite3.connect(path)
    blob = db.execute("SELECT scene_blob FROM capture").fetchone()[0]
    h = 0xCBF29CE484222325
    for b in blob:
        h = ((h ^ b) * 0x100000001B3) & 0xFFFFFFFFFFFFFFFF
    db.execute("UPDATE capture SET scene_hash = ?", ("%016x" % h,))
    db.commit()
    db.close()


if __name__ == "__main__":
    main()
