# Independent reference values for the emoface analysis tests.
#
# Reads the committed fixture (a server export of 19 simulated participants) with jsonlite,
# rescales and aggregates it itself, and computes the paper's statistics with afex, car and
# base R. Writes reference-values.csv (analysis, effect, outcome, level, statistic, value).
# The tests quote these numbers; R is not needed to run them.
#
#   Rscript analysis/reference/reference.R            # from the repo root
#
# Versions used for the committed numbers are written to reference-sessioninfo.txt.

suppressPackageStartupMessages({
  library(jsonlite)
  library(afex)
  library(car)
})

args <- commandArgs(trailingOnly = FALSE)
here <- dirname(normalizePath(sub("^--file=", "", args[grep("^--file=", args)])))
fixture <- file.path(here, "..", "tests", "fixtures", "sim19-export.json")
out_csv <- file.path(here, "reference-values.csv")

ex <- fromJSON(fixture, simplifyVector = FALSE)
rows <- list()
for (doc in ex$results) {
  labels <- vapply(doc$protocol$labels, function(l) l$id, "")
  pts <- doc$protocol$scale$points
  npts <- doc$protocol$naturalness$points
  for (t in doc$trials) {
    if (isTRUE(t$practice)) next
    r <- vapply(labels, function(l) (t$ratings[[l]] - 1) / (pts - 1), 0)
    row <- data.frame(
      participant = doc$participant$id, condition = t$conditionId, expression = t$expression,
      t(r), naturalness = (t$naturalness - 1) / (npts - 1), nrShows = t$nrShows,
      check.names = FALSE, stringsAsFactors = FALSE
    )
    row$mean_intensity <- mean(r)
    row$target_intensity <- r[[t$expression]]
    rows[[length(rows) + 1]] <- row
  }
}
trials <- do.call(rbind, rows)
labels <- vapply(ex$results[[1]]$protocol$labels, function(l) l$id, "")
expressions <- unlist(ex$results[[1]]$protocol$expressions)
outcomes <- c(labels, "naturalness", "nrShows", "mean_intensity", "target_intensity")
mv_outcomes <- c(labels, "naturalness", "nrShows", "target_intensity")

res <- data.frame()
put <- function(analysis, effect, outcome, level, statistic, value) {
  res <<- rbind(res, data.frame(
    analysis = analysis, effect = effect, outcome = outcome, level = level,
    statistic = statistic, value = format(value, digits = 10), stringsAsFactors = FALSE
  ))
}

# participant x expression means over a set of conditions
pe_means <- function(conds) {
  d <- trials[trials$condition %in% conds, ]
  aggregate(d[outcomes], by = list(participant = d$participant, expression = d$expression), FUN = mean)
}
# participant means over expressions, for one condition set
p_means <- function(conds) {
  d <- trials[trials$condition %in% conds, ]
  m <- aggregate(d[outcomes], by = list(participant = d$participant), FUN = mean)
  m[order(m$participant), ]
}

gg_eps <- function(fit, term) {
  s <- summary(fit)
  s$pval.adjustments[term, "GG eps"]
}

# ---- Table 3: one-way RM ANOVA of expression, conditions 1-3, GG ----------------------------
prof <- pe_means(c(1, 2, 3))
for (o in outcomes) {
  fit <- aov_ez(id = "participant", dv = o, data = prof, within = "expression",
                anova_table = list(correction = "GG", es = "none"))
  a <- fit$anova_table
  put("table3", "expression", o, "", "df", a[1, "num Df"])
  put("table3", "expression", o, "", "error_df", a[1, "den Df"])
  put("table3", "expression", o, "", "F", a[1, "F"])
  put("table3", "expression", o, "", "p", a[1, "Pr(>F)"])
  put("table3", "expression", o, "", "eps", gg_eps(fit, "expression"))
}

# ---- factor x expression interactions (GG) and main effects -------------------------------
levels_of <- list(
  morphology = list(a = "female", b = "male", ac = 3, bc = 1),
  view = list(a = "frontal", b = "lateral", ac = 1, bc = 6),
  intensity = list(a = "low", b = "high", ac = c(4, 5), bc = c(1, 2)),
  distance = list(a = "1 m", b = "3 m", ac = c(1, 4), bc = c(2, 5))
)
for (f in names(levels_of)) {
  L <- levels_of[[f]]
  da <- pe_means(L$ac); da$level <- L$a
  db <- pe_means(L$bc); db$level <- L$b
  d <- rbind(da, db)
  names(d)[names(d) == "level"] <- f
  for (o in outcomes) {
    fit <- aov_ez(id = "participant", dv = o, data = d, within = c(f, "expression"),
                  anova_table = list(correction = "GG", es = "none"))
    a <- fit$anova_table
    term <- paste0(f, ":expression")
    put("interaction", term, o, "", "df1_gg", a[term, "num Df"])
    put("interaction", term, o, "", "df2_gg", a[term, "den Df"])
    put("interaction", term, o, "", "F", a[term, "F"])
    put("interaction", term, o, "", "p_gg", a[term, "Pr(>F)"])
    put("interaction", term, o, "", "eps", gg_eps(fit, term))
    if (f %in% c("morphology", "view")) {
      # main effect F(1, n-1) of the factor (same as in the factor x expression ANOVA)
      put("main", f, o, "", "F", a[f, "F"])
      put("main", f, o, "", "p", a[f, "Pr(>F)"])
    }
  }
}

# ---- distance x intensity univariate (conditions 1, 2, 4, 5) ------------------------------
di <- do.call(rbind, lapply(list(c(1, "1 m", "high"), c(2, "3 m", "high"), c(4, "1 m", "low"), c(5, "3 m", "low")),
  function(x) { m <- p_means(as.numeric(x[1])); m$distance <- x[2]; m$intensity <- x[3]; m }))
for (o in outcomes) {
  fit <- aov_ez(id = "participant", dv = o, data = di, within = c("distance", "intensity"),
                anova_table = list(es = "none"))
  a <- fit$anova_table
  for (term in c("distance", "intensity", "distance:intensity")) {
    put("factorial", term, o, "", "F", a[term, "F"])
    put("factorial", term, o, "", "p", a[term, "Pr(>F)"])
  }
}

# ---- multivariate: Hotelling T^2 on contrast scores (car::linearHypothesis) ---------------
mv <- function(conds) as.matrix(p_means(conds)[mv_outcomes])
contrasts <- list(
  morphology = mv(3) - mv(1),
  view = mv(1) - mv(6),
  distance = (mv(1) + mv(4)) / 2 - (mv(2) + mv(5)) / 2,
  intensity = (mv(4) + mv(5)) / 2 - (mv(1) + mv(2)) / 2,
  "distance:intensity" = (mv(4) - mv(1)) - (mv(5) - mv(2))
)
for (eff in names(contrasts)) {
  D <- contrasts[[eff]]
  fit <- lm(D ~ 1)
  lh <- linearHypothesis(fit, "(Intercept) = 0")
  # exact F from the Hotelling-Lawley statistic (single df hypothesis: all four tests agree)
  n <- nrow(D); p <- ncol(D)
  HL <- sum(diag(lh$SSPH %*% solve(lh$SSPE)))
  Fv <- HL * (n - p) / p
  put("multivariate", eff, "", "", "T2", HL * (n - 1))
  put("multivariate", eff, "", "", "F", Fv)
  put("multivariate", eff, "", "", "df1", p)
  put("multivariate", eff, "", "", "df2", n - p)
  put("multivariate", eff, "", "", "p", pf(Fv, p, n - p, lower.tail = FALSE))
  # cross-check with stats::anova.mlm's Hotelling-Lawley approximation (exact here)
  am <- anova(fit, test = "Hotelling-Lawley")
  put("multivariate", eff, "", "", "F_anova_mlm", am[1, "approx F"])
}

# ---- Table 2 and other paired t-tests -----------------------------------------------------
lo <- pe_means(c(4, 5)); hi <- pe_means(c(1, 2))
for (e in expressions) {
  x <- lo[lo$expression == e, ]; y <- hi[hi$expression == e, ]
  stopifnot(all(x$participant == y$participant))
  tt <- t.test(x$target_intensity, y$target_intensity, paired = TRUE)
  put("table2", "intensity", "target_intensity", e, "low", mean(x$target_intensity))
  put("table2", "intensity", "target_intensity", e, "high", mean(y$target_intensity))
  put("table2", "intensity", "target_intensity", e, "t", tt$statistic)
  put("table2", "intensity", "target_intensity", e, "p", tt$p.value)
}
for (f in c("morphology", "view")) {
  L <- levels_of[[f]]
  a <- pe_means(L$ac); b <- pe_means(L$bc)
  for (e in expressions) for (o in c("naturalness", "afraid", "sad", "target_intensity")) {
    x <- a[a$expression == e, o]; y <- b[b$expression == e, o]
    tt <- t.test(x, y, paired = TRUE)
    put("paired", f, o, e, "t", tt$statistic)
    put("paired", f, o, e, "p", tt$p.value)
  }
}

# ---- Table 4 and uniqueness (conditions 1-3) ------------------------------------------------
for (e in expressions) {
  d <- prof[prof$expression == e, ]
  avg <- mean(d$mean_intensity); tgt <- mean(d$target_intensity)
  put("table4", "", "", e, "average", avg)
  put("table4", "", "", e, "target", tgt)
  put("table4", "", "", e, "quality", tgt / (avg * length(labels)))
  for (l in setdiff(labels, e)) {
    tt <- t.test(d[[e]], d[[l]], paired = TRUE)
    put("uniqueness", e, l, e, "t", tt$statistic)
    put("uniqueness", e, l, e, "p", tt$p.value)
  }
}

# ---- expressions compared pairwise (conditions 1-3) ---------------------------------------
for (o in c("naturalness", "target_intensity", "nrShows")) {
  ex_sorted <- sort(expressions)
  for (i in seq_along(ex_sorted)) for (j in seq_along(ex_sorted)) if (i < j) {
    a <- prof[prof$expression == ex_sorted[i], ]; b <- prof[prof$expression == ex_sorted[j], ]
    stopifnot(all(a$participant == b$participant))
    tt <- t.test(a[[o]], b[[o]], paired = TRUE)
    put("pairwise", ex_sorted[i], o, ex_sorted[j], "t", tt$statistic)
    put("pairwise", ex_sorted[i], o, ex_sorted[j], "p", tt$p.value)
  }
}

# ---- correlation across participants (all trials) -----------------------------------------
pm <- aggregate(trials[c("naturalness", "target_intensity")], by = list(participant = trials$participant), FUN = mean)
ct <- cor.test(pm$naturalness, pm$target_intensity, method = "pearson")
put("correlation", "", "", "", "r", ct$estimate)
put("correlation", "", "", "", "n", nrow(pm))
put("correlation", "", "", "", "p", ct$p.value)

write.csv(res, out_csv, row.names = FALSE)
writeLines(capture.output(sessionInfo()), file.path(here, "reference-sessioninfo.txt"))
cat("wrote", nrow(res), "values to", out_csv, "\n")
