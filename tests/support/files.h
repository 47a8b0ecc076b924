/* Files in tests: a whole file read into memory, a text written, lines
 * counted (the results files and traces the programs write). */
#ifndef MCPLAN_TEST_FILES_H
#define MCPLAN_TEST_FILES_H

/* The whole file as a NUL-terminated string (free() it), or NULL if it
 * cannot be read. */
char *tfile_read(const char *path);
/* Write `text` as the whole file. 0, or -1 if it cannot be written. */
int tfile_write(const char *path, const char *text);
/* Newlines in `text`. */
int tfile_lines(const char *text);

#endif
