#!/usr/bin/env python3
"""check_errors_doc.py -- every message a user can see is in docs/errors.md.

Reads the format strings of the calls that make user-visible messages and
fails, listing them, when one of them is not in docs/errors.md word for
word (whitespace aside; a leading "whitted: " is the CLI's prefix):

  src/nff.c            perr(ps, "...")                 NFF parse errors
  src/*.c              rti_msg_printf(msg, size, "...") rt_render_check's
                                                       messages (camera,
                                                       image, settings)
  tools/whitted.c      usage_error("..."), fprintf(stderr, "whitted: ...")
  tools/scene_file.c,  snprintf(err/msg, ..., "...") and wt_err(...)
  tools/image_io.c,    messages the CLI prints as they are
  tools/image_exr.c,
  tools/camera_path.c  (--frames files)
  tools/model_load.c   snprintf(r->err/err, ...), note(m, ...): model files
  tools/scene_file.c   add_note(ws, ...), snprintf(ws->notes + used, ...)
  tools/whitted_mpi.c  snprintf(err, ...), fprintf(stderr, "whitted-mpi: ...")
  (tools/mpi_render.c, batch.c, camera_frame.c and parallel.c print
  nothing: their failures come back as status codes the CLI words)

    tools/check_errors_doc.py [repository root]

Run by `make check-errors-doc` (part of make test)."""
import os
import re
import sys

LIT = r'((?:"(?:[^"\\\n]|\\.)*"\s*)+)'

# (files, regex whose group 1 is the first argument's string literal(s))
SITES = [
    (["src/nff.c"], r'\bperr\(\s*ps\s*,\s*' + LIT),
    (["src/*.c"], r'\brti_msg_printf\(\s*[a-z_]+\s*,\s*[a-z_]+\s*,\s*' + LIT),
    (["tools/whitted.c"], r'\busage_error\(\s*' + LIT),
    (["tools/whitted.c"], r'\bfprintf\(\s*stderr\s*,\s*' + LIT),
    (["tools/scene_file.c", "tools/image_io.c", "tools/image_exr.c", "tools/camera_path.c", "tools/texture_file.c",
      "tools/model_pbr.c"],
     r'\bsnprintf\(\s*(?:err|msg)\s*,\s*[a-z_ ]+\s*,\s*' + LIT),
    (["tools/scene_file.c", "tools/image_io.c", "tools/image_exr.c"],
     r'\bwt_err\(\s*[a-z_]+\s*,\s*[a-z_ ]+\s*,\s*' + LIT),
    # model files (Assimp): errors into r->err, notes into m->notes
    (["tools/model_load.c", "tools/whitted_mpi.c"],
     r'\bsnprintf\(\s*(?:r->)?err\s*,\s*(?:r->)?n\s*,\s*' + LIT),
    (["tools/model_load.c"], r'\bnote\(\s*(?:r->)?m\s*,\s*' + LIT),
    # the notes a scene file leaves for the CLI to print
    (["tools/scene_file.c"], r'\badd_note\(\s*ws\s*,\s*(?:[^"]*\?\s*)?' + LIT),
    (["tools/scene_file.c"], r'\bsnprintf\(\s*ws->notes\s*\+\s*used\s*,[^,]+,\s*' + LIT),
    # whitted-mpi's own lines (the rest is the CLI's)
    (["tools/whitted_mpi.c"], r'\bfprintf\(\s*stderr\s*,\s*' + LIT),
]

# Format strings that are not messages of their own: bare "%s" relays of a
# message listed elsewhere, progress redraws, separators.
def is_relay(fmt):
    rest = re.sub(r'%[-0-9.*]*(?:zu|llu|ld|[sdgcux])', '', fmt)
    return not re.search(r'[A-Za-z]{2}', rest)


def unescape(lits):
    s = "".join(re.findall(r'"((?:[^"\\\n]|\\.)*)"', lits))
    return (s.replace('\\n', '\n').replace('\\r', '\r').replace('\\t', ' ').replace("\\'", "'")
            .replace('\\"', '"').replace('\\\\', '\\').replace('%%', '%'))


def norm(s):
    return " ".join(s.split())


def documented(line, spans):
    """In a `...` span of the doc word for word, or with each %s of the
    code standing for what the doc writes in its place (`%s: is a PNG
    image, not an NFF scene (did you mean -o?)` for `%s: is %s, not an NFF
    scene%s`)."""
    n = norm(line)
    # "'fg': %s" relays what an add refused: the doc's "'%s': %s"
    n = re.sub(r"^'[a-z]+': %s$", "'%s': %s", n)
    if any(n in sp for sp in spans):
        return True
    # any conversion of the code (%u, %ld, %llu, %.*s, %.40s ...) stands for
    # what the doc writes there (%d, %s, an example)
    n = re.sub(r'%[-0-9.*]*(?:zu|llu|lld|ld|lu|[sdgcux])', '%s', n)
    parts = [re.escape(p) for p in n.split("%s")]
    if len(parts) == 1:
        return False
    rx = re.compile(".*".join(parts))
    return any(rx.search(sp) for sp in spans)


def main(root):
    import glob
    spans = [norm(sp) for sp in re.findall(r"`([^`]+)`", open(os.path.join(root, "docs", "errors.md")).read())]
    missing, seen = [], 0
    for files, pat in SITES:
        paths = sorted({p for f in files for p in glob.glob(os.path.join(root, f))})
        for path in paths:
            text = open(path).read()
            for m in re.finditer(pat, text):
                fmt = unescape(m.group(1)).strip("\n")
                for prefix in ("whitted: ", "whitted-mpi: ", "%snote: ", "%swarning: "):
                    if fmt.startswith(prefix):
                        fmt = fmt[len(prefix):] if prefix.startswith("w") else fmt[2:]
                if fmt.startswith("\r") or is_relay(fmt):
                    continue
                seen += 1
                for line in fmt.split("\n"):
                    if line.strip() and not documented(line, spans):
                        where = "%s:%d" % (os.path.relpath(path, root), text.count("\n", 0, m.start()) + 1)
                        missing.append((where, line))
    if seen < 50:
        print("check_errors_doc: found only %d messages: the patterns no longer match the code" % seen)
        return 1
    if missing:
        print("docs/errors.md lacks %d of the %d messages users can see (add them, word for word):"
              % (len(missing), seen))
        for where, fmt in missing:
            print("  %s: %s" % (where, fmt))
        return 1
    print("docs/errors.md lists all %d messages" % seen)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1] if len(sys.argv) > 1 else "."))
