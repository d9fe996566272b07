# odd but valid: Unicode text (4-byte UTF-8, combining marks)
title: "ω₁ sweep — 🐱 é"
description: "Größe, 日本語"
parameters: {mu: 0.1, alpha: 15, K: 0.9}
