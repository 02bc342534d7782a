// Resolving: docs/physics.md §1-§2, §6; (docs/run-file.md): the bare (§2.5) is physics.md's, after the ")".
// Resolving: docs/run-file.md,
// "The checkpoint" (the name on the next line); §6.1 of docs/physics.md; "§ Stability limit".
// Dangling: §6.1b (no item (b)), docs/physics.md §9 (only in a fenced block), §10.6 (an item, not a heading).
// Dangling: docs/run-file.md, "Checkpoint" (the heading starts "The checkpoint"), docs/run-file.md §2.
// Dangling: docs/no-such-doc.md §1, docs/physics.md, section 3, docs/no-such-doc.md "Analyses", and
//   docs/run-file.md "`/batches`" and "Statistics" (the second of a chain).
const char* name = "README.md";  // a string literal, no citation
