# Independent reference values for the identity tests (emoface_analysis/identity.py).
#
# Reads the committed fixtures analysis/tests/fixtures/identity-between.json (36 simulated
# participants, each sees one of six catalogue heads) and identity-within.json (20 participants,
# each sees both of two heads) with jsonlite, rescales and aggregates them itself, and computes
#   between: summary(manova(Y ~ level), test = "Hotelling-Lawley") on the participants' means;
#   within:  Hotelling's T^2 of the contrast scores (level 2 - level 1), car::linearHypothesis,
# as reference.R does for the paper's morphology test. Writes identity-values.csv
# (fixture, factor, statistic, value). R is not needed to run the tests.
#
#   Rscript analysis/reference/identity.R            # from the repo root

suppressPackageStartupMessages({
  library(jsonlite)
  library(car)
})

args <- commandArgs(trailingOnly = FALSE)
here <- dirname(normalizePath(sub("^--file=", "", args[grep("^--file=", args)])))
out_csv <- file.path(here, "identity-values.csv")

trials_of <- function(file) {
  ex <- fromJSON(file, simplifyVector = FALSE)
  rows <- list()
  for (doc in ex$results) {
    labels <- vapply(doc$protocol$labels, function(l) l$id, "")
    pts <- doc$protocol$scale$points
    npts <- doc$protocol$naturalness$points
    for (t in doc$trials) {
      if (isTRUE(t$practice) || is.null(t$identity)) next
      r <- vapply(labels, function(l) (t$ratings[[l]] - 1) / (pts - 1), 0)
      row <- data.frame(
        participant = doc$participant$id, condition = t$conditionId, expression = t$expression,
        head = t$identity$id, sex = t$identity$sex, age = t$identity$age, ancestry = t$identity$ancestry,
        t(r), naturalness = (t$naturalness - 1) / (npts - 1), nrShows = t$nrShows,
        check.names = FALSE, stringsAsFactors = FALSE
      )
      row$target_intensity <- r[[t$expression]]
      rows[[length(rows) + 1]] <- row
    }
  }
  list(trials = do.call(rbind, rows), labels = vapply(ex$results[[1]]$protocol$labels, function(l) l$id, ""))
}

res <- data.frame()
put <- function(fixture, factor, statistic, value) {
  res <<- rbind(res, data.frame(
    fixture = fixture, factor = factor, statistic = statistic,
    value = format(value, digits = 10), stringsAsFactors = FALSE
  ))
}

# participant x level means: cell means (participant x condition x expression) first, then their mean
level_means <- function(d, factor, outcomes) {
  cells <- aggregate(d[outcomes], by = list(participant = d$participant, level = d[[factor]],
                                            condition = d$condition, expression = d$expression), FUN = mean)
  aggregate(cells[outcomes], by = list(participant = cells$participant, level = cells$level), FUN = mean)
}

# ---- between participants: one-way MANOVA, Hotelling-Lawley --------------------------------
b <- trials_of(file.path(here, "..", "tests", "fixtures", "identity-between.json"))
mv <- c(b$labels, "naturalness", "nrShows", "target_intensity")
for (f in c("head", "sex", "age", "ancestry")) {
  m <- level_means(b$trials, f, mv)
  Y <- as.matrix(m[mv])
  fit <- manova(Y ~ factor(m$level))
  s <- summary(fit, test = "Hotelling-Lawley")$stats
  put("between", f, "trace", s[1, "Hotelling-Lawley"])
  put("between", f, "F", s[1, "approx F"])
  put("between", f, "df1", s[1, "num Df"])
  put("between", f, "df2", s[1, "den Df"])
  put("between", f, "p", s[1, "Pr(>F)"])
  put("between", f, "n", nrow(Y))
}

# ---- within participants: Hotelling T^2 of the contrast scores (car::linearHypothesis) -------
w <- trials_of(file.path(here, "..", "tests", "fixtures", "identity-within.json"))
for (f in c("head", "age", "ancestry")) {
  m <- level_means(w$trials, f, mv)
  lv <- sort(unique(m$level))
  a <- m[m$level == lv[2], ]; z <- m[m$level == lv[1], ]
  a <- a[order(a$participant), ]; z <- z[order(z$participant), ]
  stopifnot(all(a$participant == z$participant))
  D <- as.matrix(a[mv]) - as.matrix(z[mv])
  fit <- lm(D ~ 1)
  lh <- linearHypothesis(fit, "(Intercept) = 0")
  n <- nrow(D); p <- ncol(D)
  HL <- sum(diag(lh$SSPH %*% solve(lh$SSPE)))
  Fv <- HL * (n - p) / p
  put("within", f, "T2", HL * (n - 1))
  put("within", f, "F", Fv)
  put("within", f, "df1", p)
  put("within", f, "df2", n - p)
  put("within", f, "p", pf(Fv, p, n - p, lower.tail = FALSE))
  put("within", f, "n", n)
}

write.csv(res, out_csv, row.names = FALSE)
cat("wrote", out_csv, "\n")
