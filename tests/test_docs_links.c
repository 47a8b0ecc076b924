/* Every relative link and image in README.md and in each .md page under
 * docs/ names a file in the tree, and every #anchor a heading of the page
 * it points into. The
 * README sends a newcomer to pages under docs/ for every number it quotes;
 * a page renamed or a heading reworded must fail here, naming the file,
 * the line and the link, not in a reader's browser.
 *
 * What counts as a link: Markdown inline links and images, `[text](dest)`
 * and `![alt](dest)` (the text may run over several lines), and reference
 * definitions `[id]: dest`, outside fenced code blocks and code spans.
 * External destinations (a scheme such as https: or mailto:) are not
 * fetched: the test runs offline. A relative destination is resolved from
 * the page's own folder, must stay inside the repository, must not point
 * into build/ (generated, not in the tree) and must exist (a file or a
 * folder). An anchor must match a heading of its target Markdown page as
 * GitHub names them: lower case, punctuation dropped, spaces to hyphens,
 * "-1", "-2" for repeated headings.
 *
 * A last case asks the converse: every file under docs/figures/ and
 * docs/img/ (the committed rows, figures and pictures) is linked from some
 * page, so a result moved between pages cannot lose its CSV.
 *
 * It runs from the repository root (tools/run-tests.sh does) and never
 * skips: without README.md it fails. A first case feeds the checker a
 * page with known good and broken links, so a checker that accepts
 * everything cannot pass. */
#include <dirent.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <cmocka.h>

#include "support/files.h"

#define MAX_PATH 1024
#define MAX_DOCS 256
#define MAX_ERRS 200
#define MAX_TARGETS 1024

/* What a run of the checker found: each broken link as "FILE:LINE: why",
 * and how many links of each kind it looked at. */
typedef struct errs {
  int n;
  char msg[MAX_ERRS][6 * MAX_PATH];
  int relative, anchors, external;
  /* Every file or folder a link resolved to, once each. */
  int n_targets;
  char targets[MAX_TARGETS][MAX_PATH];
} errs;

static void add_target(errs *e, const char *path) {
  for (int i = 0; i < e->n_targets; i++)
    if (!strcmp(e->targets[i], path)) return;
  assert_true(e->n_targets < MAX_TARGETS);
  snprintf(e->targets[e->n_targets++], MAX_PATH, "%s", path);
}

static int is_target(const errs *e, const char *path) {
  for (int i = 0; i < e->n_targets; i++)
    if (!strcmp(e->targets[i], path)) return 1;
  return 0;
}

static void add_err(errs *e, const char *file, int line, const char *dest,
                    const char *why) {
  if (e->n < MAX_ERRS)
    snprintf(e->msg[e->n], sizeof e->msg[0], "%s:%d: (%s): %s", file, line,
             dest, why);
  e->n++;
}

/* ---- Headings and their anchors ---- */

/* A fence line: up to any indentation (fences sit inside list items too),
 * then three or more ` or ~. Returns the fence character or 0. */
static char fence_of(const char *line, const char *end) {
  while (line < end && (*line == ' ' || *line == '\t')) line++;
  if (end - line >= 3 && (line[0] == '`' || line[0] == '~') &&
      line[1] == line[0] && line[2] == line[0])
    return line[0];
  return 0;
}

/* Decode one UTF-8 sequence at s (at most n bytes); its length in *len. A
 * malformed byte is taken as itself. */
static uint32_t utf8_at(const unsigned char *s, size_t n, int *len) {
  int k = s[0] >= 0xf0 ? 4 : s[0] >= 0xe0 ? 3
                         : s[0] >= 0xc0   ? 2
                                          : 1;
  if ((size_t)k > n) k = 1;
  uint32_t c = k == 1 ? s[0] : (uint32_t)(s[0] & (0x7f >> k));
  for (int i = 1; i < k; i++) {
    if ((s[i] & 0xc0) != 0x80) {
      *len = 1;
      return s[0];
    }
    c = (c << 6) | (s[i] & 0x3f);
  }
  *len = k;
  return c;
}

/* Non-ASCII code points GitHub drops from an anchor: Latin-1 punctuation
 * and signs, general punctuation (dashes, quotes), arrows, mathematical
 * and technical symbols, box drawing, CJK punctuation. Letters stay. */
static int dropped_symbol(uint32_t c) {
  return (c >= 0x80 && c <= 0xbf) || c == 0xd7 || c == 0xf7 ||
         (c >= 0x2000 && c <= 0x2bff) || (c >= 0x3000 && c <= 0x303f);
}

/* The anchor GitHub gives the heading text [s, end): lower case, link
 * destinations left out (only a link's text is shown), punctuation other
 * than '-' and '_' dropped, each space a '-'. */
static void slug(const char *s, const char *end, char *out, size_t n) {
  size_t k = 0;
  while (s < end && k + 5 < n) {
    unsigned char c = (unsigned char)*s;
    if (c == ']' && s + 1 < end && s[1] == '(') { /* skip "(dest)" */
      int depth = 0;
      for (s++; s < end; s++) {
        if (*s == '(') depth++;
        else if (*s == ')' && --depth == 0) break;
      }
      if (s < end) s++;
      continue;
    }
    if (c >= 0x80) {
      int len;
      uint32_t cp = utf8_at((const unsigned char *)s, (size_t)(end - s), &len);
      if (!dropped_symbol(cp)) {
        memcpy(out + k, s, (size_t)len);
        k += (size_t)len;
      }
      s += len;
      continue;
    }
    if (c >= 'A' && c <= 'Z') out[k++] = (char)(c - 'A' + 'a');
    else if ((c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') || c == '-' ||
             c == '_')
      out[k++] = (char)c;
    else if (c == ' ') out[k++] = '-';
    s++;
  }
  out[k] = '\0';
}

/* The anchors of a page, in order ("x", then "x-1" for a second "x"), as
 * one string of NUL-separated names ended by an empty one. */
static char *anchors_of(const char *text) {
  size_t cap = strlen(text) + 2, k = 0;
  char *out = malloc(cap);
  assert_non_null(out);
  char fence = 0;
  for (const char *line = text; *line;) {
    const char *end = strchr(line, '\n');
    if (!end) end = line + strlen(line);
    char f = fence_of(line, end);
    if (f && (!fence || f == fence)) fence = fence ? 0 : f;
    else if (!fence) {
      const char *p = line;
      int sp = 0;
      while (p < end && *p == ' ' && sp < 3) p++, sp++;
      int h = 0;
      while (p < end && *p == '#') p++, h++;
      if (h >= 1 && h <= 6 && (p == end || *p == ' ')) {
        while (p < end && *p == ' ') p++;
        const char *q = end;
        while (q > p && (q[-1] == ' ' || q[-1] == '\r')) q--;
        while (q > p && q[-1] == '#') q--; /* closing #s */
        char base[MAX_PATH], name[MAX_PATH + 16];
        slug(p, q, base, sizeof base);
        /* GitHub numbers repeats: the n-th repeat of "x" is "x-n". */
        int seen = 0;
        snprintf(name, sizeof name, "%s", base);
        for (;;) {
          int dup = 0;
          for (const char *a = out; a < out + k; a += strlen(a) + 1)
            if (!strcmp(a, name)) dup = 1;
          if (!dup) break;
          snprintf(name, sizeof name, "%s-%d", base, ++seen);
        }
        size_t len = strlen(name) + 1;
        if (k + len + 1 > cap) {
          cap = 2 * (k + len + 1);
          out = realloc(out, cap);
          assert_non_null(out);
        }
        memcpy(out + k, name, len);
        k += len;
      }
    }
    line = *end ? end + 1 : end;
  }
  out[k] = '\0';
  return out;
}

static int has_anchor(const char *anchors, const char *name) {
  for (const char *a = anchors; *a; a += strlen(a) + 1)
    if (!strcmp(a, name)) return 1;
  return 0;
}

/* ---- Paths ---- */

/* dir + "/" + rel with "." and ".." resolved, into out. -1 if it climbs
 * above the repository root. */
static int join(const char *dir, const char *rel, char *out, size_t n) {
  char buf[2 * MAX_PATH + 2];
  snprintf(buf, sizeof buf, "%s%s%s", dir, *dir ? "/" : "", rel);
  char *seg[256];
  int ns = 0;
  for (char *t = strtok(buf, "/"); t; t = strtok(NULL, "/")) {
    if (!strcmp(t, ".")) continue;
    if (!strcmp(t, "..")) {
      if (ns == 0) return -1;
      ns--;
      continue;
    }
    if (ns < 256) seg[ns++] = t;
  }
  size_t k = 0;
  out[0] = '\0';
  for (int i = 0; i < ns; i++)
    k += (size_t)snprintf(out + k, k < n ? n - k : 0, "%s%s", i ? "/" : "",
                          seg[i]);
  if (ns == 0) snprintf(out, n, ".");
  return 0;
}

static void dir_of(const char *path, char *out, size_t n) {
  const char *slash = strrchr(path, '/');
  size_t len = slash ? (size_t)(slash - path) : 0;
  if (len >= n) len = n - 1;
  memcpy(out, path, len);
  out[len] = '\0';
}

/* "%20" and the like, as a browser would decode them. */
static void percent_decode(char *s) {
  char *w = s;
  for (char *r = s; *r; r++) {
    unsigned hi, lo;
    if (r[0] == '%' && r[1] && r[2] && sscanf(r + 1, "%1x%1x", &hi, &lo) == 2) {
      *w++ = (char)(hi * 16 + lo);
      r += 2;
    } else {
      *w++ = *r;
    }
  }
  *w = '\0';
}

/* ---- Links ---- */

/* Check one destination `dest` found at `file`:`line`; `text` is the page
 * itself (for its own anchors). */
static void check_dest(const char *file, const char *text, int line,
                       const char *dest, errs *e) {
  const char *p = dest;
  if ((*p >= 'a' && *p <= 'z') || (*p >= 'A' && *p <= 'Z')) {
    while (*p && (strchr("+.-", *p) || (*p >= 'a' && *p <= 'z') ||
                  (*p >= 'A' && *p <= 'Z') || (*p >= '0' && *p <= '9')))
      p++;
    if (*p == ':') { /* https:, mailto:, ...: not fetched offline */
      e->external++;
      return;
    }
  }
  if (!*dest) {
    add_err(e, file, line, dest, "empty destination");
    return;
  }
  char path[MAX_PATH], anchor[MAX_PATH] = "";
  snprintf(path, sizeof path, "%s", dest);
  char *hash = strchr(path, '#');
  if (hash) {
    snprintf(anchor, sizeof anchor, "%s", hash + 1);
    *hash = '\0';
  }
  percent_decode(path);
  percent_decode(anchor);
  char target[MAX_PATH];
  if (!*path) {
    snprintf(target, sizeof target, "%s", file); /* "#x": this page */
  } else {
    e->relative++;
    if (path[0] == '/') {
      add_err(e, file, line, dest,
              "an absolute path; links are relative to the page");
      return;
    }
    char dir[MAX_PATH];
    dir_of(file, dir, sizeof dir);
    if (join(dir, path, target, sizeof target)) {
      add_err(e, file, line, dest, "leaves the repository");
      return;
    }
    if (!strcmp(target, "build") || !strncmp(target, "build/", 6)) {
      add_err(e, file, line, dest,
              "points into build/, which is generated, not in the tree");
      return;
    }
    struct stat st;
    if (stat(target, &st)) {
      char why[MAX_PATH + 40];
      snprintf(why, sizeof why, "no such file: %s", target);
      add_err(e, file, line, dest, why);
      return;
    }
    add_target(e, target);
  }
  if (!*anchor) return;
  e->anchors++;
  size_t tl = strlen(target);
  if (tl < 3 || strcmp(target + tl - 3, ".md")) {
    add_err(e, file, line, dest, "an anchor into a file that is not Markdown");
    return;
  }
  char *other = strcmp(target, file) ? tfile_read(target) : NULL;
  char *anchors = anchors_of(other ? other : text);
  if (!has_anchor(anchors, anchor)) {
    char why[2 * MAX_PATH + 64];
    snprintf(why, sizeof why, "no heading with anchor #%s in %s", anchor,
             target);
    add_err(e, file, line, dest, why);
  }
  free(anchors);
  free(other);
}

/* The destination of an inline link whose '(' is at *s: "<dest>" or a run
 * without spaces and with balanced parentheses, then an optional title.
 * Copies it into out; returns 0, or -1 if it is no destination. */
static int read_dest(const char *s, char *out, size_t n) {
  const char *p = s + 1;
  while (*p == ' ' || *p == '\n') p++;
  size_t k = 0;
  if (*p == '<') {
    for (p++; *p && *p != '>' && *p != '\n'; p++)
      if (k + 1 < n) out[k++] = *p;
    if (*p != '>') return -1;
  } else {
    int depth = 0;
    for (; *p && *p != ' ' && *p != '\n'; p++) {
      if (*p == '(') depth++;
      else if (*p == ')' && depth-- == 0) break;
      if (k + 1 < n) out[k++] = *p;
    }
    if (*p != ')' && *p != ' ' && *p != '\n') return -1;
  }
  out[k] = '\0';
  return 0;
}

/* Every link of one page. `file` is its path from the repository root
 * (links resolve from its folder), `text` its contents. */
static void check_text(const char *file, const char *text, errs *e) {
  int line = 1, at_line_start = 1;
  char fence = 0;
  for (const char *s = text; *s;) {
    if (at_line_start) {
      at_line_start = 0;
      const char *end = strchr(s, '\n');
      if (!end) end = s + strlen(s);
      char f = fence_of(s, end);
      if (f && (!fence || f == fence)) {
        fence = fence ? 0 : f;
        s = end;
        continue;
      }
      if (fence) {
        s = end;
        continue;
      }
      /* A reference definition: "[id]: dest" alone on its line. */
      const char *p = s;
      while (p < end && *p == ' ') p++;
      if (*p == '[' && p[1] != '^') {
        const char *q = memchr(p, ']', (size_t)(end - p));
        if (q && q[1] == ':' && q + 2 < end) {
          q += 2;
          while (q < end && *q == ' ') q++;
          char dest[MAX_PATH];
          size_t len = 0;
          while (q + len < end && q[len] != ' ') len++;
          if (len >= sizeof dest) len = sizeof dest - 1;
          memcpy(dest, q, len);
          dest[len] = '\0';
          if (*dest == '<' && len > 1 && dest[len - 1] == '>') {
            memmove(dest, dest + 1, len - 2);
            dest[len - 2] = '\0';
          }
          check_dest(file, text, line, dest, e);
          s = end;
          continue;
        }
      }
    }
    if (*s == '\n') {
      line++;
      at_line_start = 1;
      s++;
      continue;
    }
    if (*s == '\\' && s[1] && s[1] != '\n') { /* an escaped character */
      s += 2;
      continue;
    }
    if (*s == '`') { /* a code span: to the next run of as many backticks */
      size_t run = 0;
      while (s[run] == '`') run++;
      const char *q = s + run;
      const char *close = NULL;
      while (*q) {
        if (*q == '\n' && q[1] == '\n') break; /* not past a paragraph */
        if (*q == '`') {
          size_t r = 0;
          while (q[r] == '`') r++;
          if (r == run) {
            close = q;
            break;
          }
          q += r;
          continue;
        }
        q++;
      }
      if (close) {
        for (const char *c = s; c < close; c++)
          if (*c == '\n') line++;
        s = close + run;
      } else {
        s += run;
      }
      continue;
    }
    if (s[0] == ']' && s[1] == '(') {
      char dest[MAX_PATH];
      if (!read_dest(s + 1, dest, sizeof dest))
        check_dest(file, text, line, dest, e);
      s += 2;
      continue;
    }
    s++;
  }
}

/* ---- The pages ---- */

static int cmp_str(const void *a, const void *b) {
  return strcmp(*(char *const *)a, *(char *const *)b);
}

/* Every .md file under dir, recursively, appended to list. */
static void find_md(const char *dir, char **list, int *n) {
  DIR *d = opendir(dir);
  assert_non_null(d);
  struct dirent *ent;
  while ((ent = readdir(d))) {
    if (ent->d_name[0] == '.') continue;
    char path[MAX_PATH];
    snprintf(path, sizeof path, "%s/%s", dir, ent->d_name);
    struct stat st;
    if (stat(path, &st)) continue;
    size_t len = strlen(path);
    if (S_ISDIR(st.st_mode)) find_md(path, list, n);
    else if (len > 3 && !strcmp(path + len - 3, ".md")) {
      assert_true(*n < MAX_DOCS);
      list[(*n)++] = strdup(path);
    }
  }
  closedir(d);
}

static errs found; /* large: not on the stack */

/* The checker on a page with known links, every kind of break among
 * them: it must report exactly the broken ones, with their lines. The page
 * sits (virtually) in docs/, so its links resolve from there. */
static void test_checker_finds_each_break(void **st) {
  (void)st;
  const char *page =
      "# A page\n"                                                  /* 1 */
      "\n"                                                          /* 2 */
      "[ok](lcm.md) and [gone](nothing-here.md)\n"                  /* 3: gone */
      "![img](img/lcm-spy.png) ![bad](img/none.png)\n"              /* 4: bad */
      "[up](../README.md) [out](../../x.md)\n"                      /* 5: out */
      "`[in code](missing.md)` and\n"                               /* 6: ignored */
      "```sh\n"                                                     /* 7 */
      "[in a fence](missing.md)\n"                                  /* 8: ignored */
      "```\n"                                                       /* 9 */
      "[across\n"                                                   /* 10 */
      "lines](missing-too.md)\n"                                    /* 11: broken */
      "[web](https://example.org/x) [mail](mailto:a@b)\n"           /* 12: external */
      "## Same\n"                                                   /* 13 */
      "## Same\n"                                                   /* 14 */
      "## Two words, `code` (and --flags)\n"                        /* 15 */
      "[s](#same) [s1](#same-1) [s2](#same-2)\n"                    /* 16: #same-2 */
      "[t](#two-words-code-and---flags)\n"                          /* 17 */
      "[far](lcm.md#two-machines) [far2](lcm.md#no-such-heading)\n" /* 18 */
      "[b](../build/mcplan-run) [esc]\\(not-a-link.md)\n"           /* 19: build */
      "[ref]: missing-ref.md\n"                                     /* 20: broken */
      "[d](../tests/fuzz/) [a](/README.md)\n";                      /* 21: absolute */
  memset(&found, 0, sizeof found);
  check_text("docs/selftest.md", page, &found);
  static const int want_line[] = {3, 4, 5, 11, 16, 18, 19, 20, 21};
  static const char *want_dest[] = {
      "nothing-here.md", "img/none.png", "../../x.md",
      "missing-too.md", "#same-2", "lcm.md#no-such-heading",
      "../build/mcplan-run", "missing-ref.md", "/README.md"};
  size_t nw = sizeof want_line / sizeof want_line[0];
  for (int i = 0; i < found.n && i < MAX_ERRS; i++)
    print_message("found: %s\n", found.msg[i]);
  assert_int_equal(found.n, (int)nw);
  for (size_t i = 0; i < nw; i++) {
    char head[MAX_PATH];
    snprintf(head, sizeof head, "docs/selftest.md:%d: (%s):", want_line[i],
             want_dest[i]);
    assert_memory_equal(found.msg[i], head, strlen(head));
  }
  assert_int_equal(found.external, 2);
  /* lcm.md, gone, lcm-spy, none, README, x, across, 2 far, b, ref, d, a */
  assert_int_equal(found.relative, 13);
  assert_int_equal(found.anchors, 6);
}

/* The README and every page under docs/ (their names into docs, README
 * first, the others sorted; free them), each checked into `found`: how
 * many. */
static int check_pages(char **docs) {
  int n = 0;
  docs[n++] = strdup("README.md");
  find_md("docs", docs, &n);
  qsort(docs + 1, (size_t)(n - 1), sizeof docs[0], cmp_str);
  memset(&found, 0, sizeof found);
  for (int i = 0; i < n; i++) {
    char *text = tfile_read(docs[i]);
    if (!text) fail_msg("%s: cannot be read", docs[i]);
    check_text(docs[i], text, &found);
    free(text);
  }
  return n;
}

/* The repository's own pages. */
static void test_readme_and_docs_links(void **st) {
  (void)st;
  struct stat sb;
  if (stat("README.md", &sb) || stat("docs", &sb))
    fail_msg("README.md or docs/ not found: run from the repository root");
  char *docs[MAX_DOCS];
  int n = check_pages(docs);
  print_message(
      "%d pages, %d relative links, %d anchors, %d external "
      "(not fetched)\n",
      n, found.relative, found.anchors, found.external);
  for (int i = 0; i < found.n && i < MAX_ERRS; i++)
    print_error("%s\n", found.msg[i]);
  for (int i = 0; i < n; i++) free(docs[i]);
  if (found.n) fail_msg("%d broken links (listed above)", found.n);
  /* The README links every results page, and the pages link their CSVs:
   * far fewer links means the checker stopped seeing them. */
  assert_true(n >= 10);
  assert_true(found.relative >= 150);
}

/* Every committed figure, CSV and picture under docs/figures/ and docs/img/
 * is linked from some page: results moved between pages must keep the
 * link to their rows and figures. */
static void test_every_figure_is_linked(void **st) {
  (void)st;
  char *docs[MAX_DOCS];
  int n = check_pages(docs);
  for (int i = 0; i < n; i++) free(docs[i]);
  static const char *dirs[] = {"docs/figures", "docs/img"};
  int files = 0, orphans = 0;
  for (size_t d = 0; d < sizeof dirs / sizeof dirs[0]; d++) {
    DIR *dir = opendir(dirs[d]);
    if (!dir) fail_msg("%s: not found: run from the repository root", dirs[d]);
    struct dirent *ent;
    while ((ent = readdir(dir))) {
      if (ent->d_name[0] == '.') continue;
      char path[MAX_PATH];
      snprintf(path, sizeof path, "%s/%s", dirs[d], ent->d_name);
      files++;
      if (!is_target(&found, path)) {
        print_error("%s: no page links it\n", path);
        orphans++;
      }
    }
    closedir(dir);
  }
  print_message("%d files under docs/figures and docs/img\n", files);
  if (orphans) fail_msg("%d files no page links (listed above)", orphans);
  assert_true(files >= 20);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_checker_finds_each_break),
      cmocka_unit_test(test_readme_and_docs_links),
      cmocka_unit_test(test_every_figure_is_linked),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
