%YAML:1.0
---

   iΫ[[[%YAML:1.0
-b--
thermal:
 .000.00, 0.000000, 1.0%%YAML:1.ÿ0
---
λλλλλro:    imYAle_re
---
thermal:
%YAML
%YAML
- .000000,ÿ0
---
λλλλλro:  -L  %%YAML:1.0
---
λλλλcML:1.1-L  %% d
      d02 :t[ aa0.01.0
--
al:
---
al:----
λλλλλro:    imYAlree_:1.0[[[[, 0.000000, 1.0%%YAML:1.ÿ0
---
λλλλλro:    imYAle_re
---
thermal:
%YAML
%YAML
- .000000,ÿ0
---
λλλλλro:  -L  %%YAML:1.0
---
λ
 