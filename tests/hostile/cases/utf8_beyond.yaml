# hostile: code point past U+10FFFF
parameters: {mu: 0.1, alpha: 15, K: 0.9}
title: ô€€
