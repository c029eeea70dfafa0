/* The PIL image checked before simavr reads it (issue 24 item 9): simavr's ELF reader
 * trusts its input (an x86 binary segfaults it), so the file is first read here as an
 * untrusted ELF: a regular, non-empty file, ELF32 little-endian, machine AVR, every section
 * header and the symbol table inside the file, the .mmcu section (chip and clock) and the
 * symbol `state` present. */
#include <elf.h>
#include <errno.h>
#include <fcntl.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "fwlink_internal.h"

#define ELF_MAX_BYTES (64u << 20)

static int bad(char *err, size_t n, const char *path, const char *why)
{
    snprintf(err, n, "%s: not an AVR firmware image: %s (allowed: the AVR ELF of the recovery "
             "firmware, build/firmware/recovery.elf)", path, why);
    return -1;
}

/* [off, off + len) inside a file of size n (no overflow) */
static int inside(uint64_t off, uint64_t len, uint64_t n) { return off <= n && len <= n - off; }

int cs_fw_elf_check(const char *path, char *err, size_t errsz)
{
    int fd = open(path, O_RDONLY | O_NONBLOCK | O_NOCTTY | O_CLOEXEC);
    if (fd < 0) {
        snprintf(err, errsz, "%s: cannot open the AVR firmware: %s", path, strerror(errno));
        return -1;
    }
    struct stat st;
    if (fstat(fd, &st) != 0 || !S_ISREG(st.st_mode)) {
        close(fd);
        return bad(err, errsz, path, "not a regular file");
    }
    if (st.st_size == 0) {
        close(fd);
        return bad(err, errsz, path, "empty file (0 bytes)");
    }
    if ((uint64_t)st.st_size > ELF_MAX_BYTES) {
        close(fd);
        return bad(err, errsz, path, "larger than 64 MiB");
    }
    size_t n = (size_t)st.st_size, got = 0;
    unsigned char *b = malloc(n);
    if (!b) {
        close(fd);
        return bad(err, errsz, path, "out of memory reading it");
    }
    while (got < n) {
        ssize_t k = read(fd, b + got, n - got);
        if (k < 0 && errno == EINTR) continue;
        if (k <= 0) break;
        got += (size_t)k;
    }
    close(fd);
    int rc = -1;
    const Elf32_Ehdr *eh = (const Elf32_Ehdr *)b;
    if (got < n) rc = bad(err, errsz, path, "could not be read whole");
    else if (n < sizeof *eh || memcmp(b, ELFMAG, SELFMAG) != 0)
        rc = bad(err, errsz, path, "no ELF header");
    else if (b[EI_CLASS] != ELFCLASS32 || b[EI_DATA] != ELFDATA2LSB)
        rc = bad(err, errsz, path, "not a 32-bit little-endian ELF (an AVR ELF is)");
    else if (eh->e_machine != EM_AVR) {
        char why[96];
        snprintf(why, sizeof why, "machine %u, not AVR (%u)", (unsigned)eh->e_machine, EM_AVR);
        rc = bad(err, errsz, path, why);
    } else if (eh->e_shentsize != sizeof(Elf32_Shdr) || eh->e_shnum == 0 ||
               !inside(eh->e_shoff, (uint64_t)eh->e_shnum * sizeof(Elf32_Shdr), n) ||
               eh->e_shstrndx >= eh->e_shnum)
        rc = bad(err, errsz, path, "section headers missing or outside the file");
    else {
        const Elf32_Shdr *sh = (const Elf32_Shdr *)(b + eh->e_shoff);
        const Elf32_Shdr *ss = &sh[eh->e_shstrndx];
        int ok = ss->sh_type != SHT_NOBITS && inside(ss->sh_offset, ss->sh_size, n);
        int have_mmcu = 0, have_state = 0, shapes = ok;
        for (unsigned i = 0; ok && i < eh->e_shnum; i++) {
            const Elf32_Shdr *s = &sh[i];
            if (s->sh_type != SHT_NOBITS && s->sh_type != SHT_NULL &&
                !inside(s->sh_offset, s->sh_size, n)) {
                shapes = ok = 0;
                break;
            }
            if (s->sh_name < ss->sh_size) {
                const char *nm = (const char *)b + ss->sh_offset + s->sh_name;
                size_t room = ss->sh_size - s->sh_name;
                if (memchr(nm, 0, room) && !strcmp(nm, ".mmcu")) have_mmcu = 1;
            }
            if (s->sh_type == SHT_SYMTAB) {
                if (s->sh_entsize != sizeof(Elf32_Sym) || s->sh_link >= eh->e_shnum) {
                    shapes = ok = 0;
                    break;
                }
                const Elf32_Shdr *str = &sh[s->sh_link];
                if (!inside(str->sh_offset, str->sh_size, n)) {
                    shapes = ok = 0;
                    break;
                }
                const Elf32_Sym *sym = (const Elf32_Sym *)(b + s->sh_offset);
                for (size_t k = 0; k < s->sh_size / sizeof *sym; k++) {
                    if (sym[k].st_name >= str->sh_size) continue;
                    const char *nm = (const char *)b + str->sh_offset + sym[k].st_name;
                    if (memchr(nm, 0, str->sh_size - sym[k].st_name) && !strcmp(nm, "state"))
                        have_state = 1;
                }
            }
        }
        if (!shapes)
            rc = bad(err, errsz, path, "a section or the symbol table lies outside the file");
        else if (!have_mmcu)
            rc = bad(err, errsz, path, "no .mmcu section (chip and clock unknown)");
        else if (!have_state)
            rc = bad(err, errsz, path, "no symbol 'state' (the firmware's rec_state)");
        else
            rc = 0;
    }
    free(b);
    return rc;
}
