# tools/plot: snake-plot, time-series figures through gnuplot's pngcairo terminal.  Reads
# logs with tools/render's reader.
$(call objs,tools/plot/snake_plot.c): CPPFLAGS += $(RENDER_CPPFLAGS) -Itools/run
$(BIN)/snake-plot: $(call objs,tools/plot/snake_plot.c) $$(RENDER_LIBS) $$(TOOLS_COMMON_LIBS)
	$(link)
$(BIN)/snake-plot: LDLIBS += $(RENDER_LDLIBS)
PROGRAMS += $(BIN)/snake-plot
