#!/usr/bin/env python3
"""Shape mutants of the YAML seeds (run_fuzzers.sh --shapes): every `key: value` line of every seed in
tests/fuzz/corpus/<target>/ with its value replaced by a value of another shape or an edge value (a list, a map,
a word, a null, 1e999, -1, .nan, a nested list, 0). Byte mutation seldom turns `0.5` into `[1, 2]`, which is what
found the readers' escaped yaml-cpp errors (docs/reliability.md "Fuzzing").

  shape_mutants.py CORPUS_DIR OUT_DIR TARGET...   writes OUT_DIR/<target>/<seed>.<line>.<k>.yaml
"""
import os
import re
import sys

VALUES = ['[1, 2]', '{a: 1}', 'abc', '~', '1e999', '-1', '.nan', '[[1, 2, 3]]', '0', '99999999999999']
KEY_LINE = re.compile(r'^(\s*(?:-\s+)?[A-Za-z_0-9]+:\s*)(\S.*?)(\s+#.*)?$')


def main():
    corpus, out, targets = sys.argv[1], sys.argv[2], sys.argv[3:]
    for t in targets:
        os.makedirs(os.path.join(out, t), exist_ok=True)
        n = 0
        for seed in sorted(os.listdir(os.path.join(corpus, t))):
            try:
                lines = open(os.path.join(corpus, t, seed), encoding='utf-8').read().split('\n')
            except UnicodeDecodeError:
                continue
            for i, line in enumerate(lines):
                m = KEY_LINE.match(line)
                if not m:
                    continue
                for k, v in enumerate(VALUES):
                    mutant = lines[:i] + [m.group(1) + v] + lines[i + 1:]
                    with open(os.path.join(out, t, f'{seed}.{i + 1}.{k}.yaml'), 'w', encoding='utf-8') as f:
                        f.write('\n'.join(mutant))
                    n += 1
        print(f'{t}: {n} shape mutants', file=sys.stderr)


if __name__ == '__main__':
    main()
